"""pipelines: the `wig` command line (`cli`) and the stages and cases it runs.

Modules: `cli` (the commands, their options and checks), `steady_cases` (steady solves and
height sweeps, their figures), `fig2` (the paper's Fig. 2 descents), `validation` (Polhamus,
rotary damping, Wieselsberger, leading-edge separation), `sink_rate` (the models' sink-rate
terms against the marched descent), `theory` (lifting line, Wieselsberger), `progress`
(progress bars and lines), `paths` (the shipped data folder).
"""
