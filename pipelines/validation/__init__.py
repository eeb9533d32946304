"""pipelines.validation: each validation with its theory and its tolerances, returning a
`pipelines.results.CaseResult` whose checks carry the verdicts (the command line, the report and
the tests read them).

Modules: `polhamus` (deltas against Polhamus' experiments), `damping` (rotary damping against
lifting line), `ground_drag` (induced drag against Wieselsberger), `le_separation` (the march's
leading-edge separation against Polhamus), `sink_rate` (the models' sink-rate terms against the
march), `fig2` (the paper's 6% claim; time-step convergence), `convergence` (lattice and time
step), `jsbsim` (our 6-DOF against JSBSim), `theory` (lifting line, Wieselsberger, slender wing).
"""
