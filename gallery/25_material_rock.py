"""Material: rock

Warped ridged noise, lighter on the heights. Tileable; shown as its base colour, its normal
map (OpenGL convention) and lit on a sphere.
"""

import texlib as tl

material = tl.materials.rock(seed=6)
