"""Multi-octave Perlin

fBm of 8 octaves of Perlin noise (lacunarity 2, gain 0.5) from a 4 by 4 base lattice, mapped
from its measured range (about +-0.73) to [0, 1] (times 0.65, plus 0.5).
"""

import texlib as tl

field = tl.fbm(tl.perlin(scale=4, seed=1), octaves=8) * 0.65 + 0.5
