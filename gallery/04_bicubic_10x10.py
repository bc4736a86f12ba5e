"""10x10 Bicubic

Value noise over a 10 by 10 lattice, interpolated by Catmull-Rom bicubic convolution (C1),
mapped from [-1, 1] to [0, 1].
"""

import texlib as tl

field = (tl.value_noise(scale=10, seed=1, interp="bicubic") + 1) / 2
