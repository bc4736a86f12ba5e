"""Material: brick wall

Bevelled bricks in a running bond, varied and grimy, in sunken mortar. Tileable; shown as
its base colour, its normal map (OpenGL convention) and lit on a sphere.
"""

import texlib as tl

material = tl.materials.brick_wall(seed=3)
