"""Bands

The lecture notes' first formula panel: f(x, y) = (1 + sin(50 x)) / 2.
"""

import texlib as tl

field = tl.bands(frequency=50)
