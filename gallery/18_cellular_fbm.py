"""Cellular fBm

fBm of 5 octaves of Voronoi F1 (4 by 4 base cells, lacunarity 2, gain 0.5).
"""

import texlib as tl

field = tl.fbm(tl.voronoi(scale=4, seed=1), octaves=5) / 1.1
