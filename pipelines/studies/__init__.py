"""pipelines.studies: the cases that compute (steady and descent solves, the paper's Fig. 2 cases,
the vehicle's aerodynamics and flight mechanics, Table 2's derivatives, database queries); each
returns a `pipelines.results.CaseResult` or plain records, never text or figures.

Modules: `steady`, `descent`, `fig2`, `database`, `derivatives`, `vehicle`, `flight`.
"""
