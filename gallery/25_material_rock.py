"""Material: rock

Warped ridged noise, lighter on the heights. Tileable; shown as its base colour beside its
normal map (OpenGL convention).
"""

import texlib as tl

material = tl.materials.rock(seed=6)
