"""aerodb: apparent-mass tensors and their database.

Modules: `schema` (names, dims, units, version), `tensors` (unit-velocity potentials; M, Mw, Nw,
Ma, their height and attitude derivatives; sink-rate tensors; the remainder tensors K and their
free-stream-wake correction), `fit` (the paper's tau polynomials), `database` (the Dataset over
heights and attitude nodes), `store` (HDF5 file with checks, digests and atomic writes), `tables`
(splines), `model` (the paper's F_3/Q_3 and the corrected full model, SI loads), `errors`.
"""
