"""Multi-octave Inflected

Turbulence: 8 octaves of |Perlin| (lacunarity 2, gain 0.5) from a 4 by 4 base lattice,
scaled by 1.3 for contrast (its measured maximum is about 0.77).
"""

import texlib as tl

field = tl.turbulence(tl.perlin(scale=4, seed=1), octaves=8) * 1.3
