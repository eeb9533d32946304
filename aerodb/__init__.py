"""aerodb: apparent-mass tensors and their database.

Modules: `tensors` (unit-velocity potentials; M, Mw, Nw, Ma, their height and
attitude derivatives; the remainder tensors K), `fit` (tau polynomials),
`database` (the Dataset over a grid of heights), `store` (HDF5 file with
checks and atomic writes), `tables` (plain-array evaluation of the families),
`model` (the paper's F_3/Q_3 and the corrected full model).
"""
