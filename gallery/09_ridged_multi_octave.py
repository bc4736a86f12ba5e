"""Multi-octave Ridged

Ridged multifractal: 8 octaves of 1 - |Perlin|, each weighted by the octave before it
(lacunarity 2, gain 0.5), from a 4 by 4 base lattice.
"""

import texlib as tl

field = tl.ridged(tl.perlin(scale=4, seed=1), octaves=8)
