"""10x10 Inflected Perlin

The absolute value of Perlin noise over a 10 by 10 lattice: creases where the noise crosses 0.
Scaled by 1.5 for contrast (the few values above 2/3 clip to white).
"""

import texlib as tl

field = tl.turbulence(tl.perlin(scale=10, seed=1), octaves=1) * 1.5
