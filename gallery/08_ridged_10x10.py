"""10x10 Ridged Perlin

One octave of ridged noise, 1 - |Perlin|, over a 10 by 10 lattice: sharp ridges where the
noise crosses 0.
"""

import texlib as tl

field = tl.ridged(tl.perlin(scale=10, seed=1), octaves=1)
