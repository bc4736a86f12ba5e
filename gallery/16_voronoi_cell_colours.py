"""Voronoi cell colours

Each cell coloured by a hash of its lattice cell (cell_value, uniform in [0, 1)); the green
and blue channels are fract(7.31 v) and fract(3.17 v) of the same value.
"""

import texlib as tl

value = tl.voronoi(scale=10, seed=1, output="cell_value")
field = tl.stack(value, tl.fract(value * 7.31), tl.fract(value * 3.17))
