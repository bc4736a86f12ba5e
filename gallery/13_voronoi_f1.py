"""Voronoi F1

Distance to the nearest of one fully jittered site per cell (10 by 10 cells, Euclidean),
exact at full jitter; scaled by 1/1.2 for display.
"""

import texlib as tl

field = tl.voronoi(scale=10, seed=1, output="f1") / 1.2
