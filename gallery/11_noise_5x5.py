"""noise(5x, 5y)

The lecture notes' second formula panel: f(x, y) = noise(5x, 5y), Perlin noise over a 5 by 5
lattice, mapped from [-1, 1] to [0, 1].
"""

import texlib as tl

field = (tl.perlin(scale=5, seed=7) + 1) / 2
