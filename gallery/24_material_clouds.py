"""Material: clouds

fBm cloud cover over a blue sky. Tileable; shown as its base colour, its normal map (OpenGL
convention) and lit on a sphere.
"""

import texlib as tl

material = tl.materials.clouds(seed=1, cover=0.5)
