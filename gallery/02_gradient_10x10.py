"""10x10 Gradient (Perlin)

Improved Perlin noise over a 10 by 10 lattice, mapped from [-1, 1] to [0, 1].
"""

import texlib as tl

field = (tl.perlin(scale=10, seed=1) + 1) / 2
