"""pipelines.reports: what a person reads and looks at, from the case results of the studies and
validations: text tables, figures (finished by one helper, `figures`), the HTML page (`html`).

Modules: `figures`, `steady`, `fig2`, `validation`, `database`, `vehicle`, `vehicle_figures`,
`flight`, `jsbsim`, `html`.
"""
