"""Material: brick wall

Bevelled bricks in a running bond, varied and grimy, in sunken mortar. Tileable; shown as
its base colour beside its normal map (OpenGL convention).
"""

import texlib as tl

material = tl.materials.brick_wall(seed=3)
