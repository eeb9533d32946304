"""pipelines: the `wig` command line and what it runs, by role, each importing only those below:

    cli/         the command table, shared options, one module per command group   (top)
    reports/     text, figures and the HTML page of the studies and validations
    validation/  each validation with its theory and its tolerances: a case result with checks
    studies/     cases that compute: steady, descent, Fig. 2, flight, the vehicle, derivatives
    results, regen, progress, paths: the case result, the cached database regeneration on
                 Dask, progress reports, the shipped data folder                    (bottom)
"""
