"""Voronoi F2 - F1

The gap between the second nearest and the nearest site: dark creases on the cell borders.
"""

import texlib as tl

field = tl.voronoi(scale=10, seed=1, output="f2-f1") * 1.5
