"""Material: wood

Growth rings wobbled by noise, fibres stretched along the grain. Tileable; shown as its base
colour, its normal map (OpenGL convention) and lit on a sphere.
"""

import texlib as tl

material = tl.materials.wood(seed=2, rings=12)
