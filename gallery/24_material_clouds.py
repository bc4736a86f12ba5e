"""Material: clouds

fBm cloud cover over a blue sky. Tileable; shown as its base colour beside its normal map
(OpenGL convention).
"""

import texlib as tl

material = tl.materials.clouds(seed=1, cover=0.5)
