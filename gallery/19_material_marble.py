"""Material: marble

Polished marble: sine veins bent by turbulence, a pale gradient, low roughness. Tileable;
shown as its base colour beside its normal map (OpenGL convention).
"""

import texlib as tl

material = tl.materials.marble(seed=7, veins=3)
