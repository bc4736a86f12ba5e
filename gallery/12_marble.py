"""Marble

The lecture notes' marble: f(x, y) = (1 + sin(50 ((x + noise(5x, 5y)) / 2))) / 2, bands
whose phase the noise bends.
"""

import texlib as tl

field = tl.marble(frequency=50, scale=5, seed=7)
