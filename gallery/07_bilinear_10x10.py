"""10x10 Bilinear

Value noise over a 10 by 10 lattice with bilinear interpolation (C0: visible cell edges),
mapped from [-1, 1] to [0, 1].
"""

import texlib as tl

field = (tl.value_noise(scale=10, seed=1, interp="bilinear") + 1) / 2
