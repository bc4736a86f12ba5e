"""Material: wood

Growth rings wobbled by noise, fibres stretched along the grain. Tileable; shown as its base
colour beside its normal map (OpenGL convention).
"""

import texlib as tl

material = tl.materials.wood(seed=2, rings=12)
