"""aerodb: apparent-mass tensors and their database (in progress).

Modules: `tensors` (unit-velocity potentials and the tensors M, Mw, Nw of one
configuration, the steady tensor model).
"""
