"""Pure noise

White noise with one independent value per pixel: ``white_noise(scale=512)`` on a 512x512
render, uniform in [0, 1).
"""

import texlib as tl

field = tl.white_noise(scale=512, seed=1)
