"""Voronoi edge lines

The true Euclidean distance to the nearest cell border (not F2 - F1), thresholded with a
smoothstep into lines of even width.
"""

import texlib as tl

field = tl.smoothstep(0.02, 0.06, tl.voronoi(scale=10, seed=1, output="edge"))
