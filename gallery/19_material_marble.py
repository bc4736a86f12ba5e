"""Material: marble

Polished marble: sine veins bent by turbulence, a pale gradient, low roughness. Tileable;
shown as its base colour, its normal map (OpenGL convention) and lit on a sphere.
"""

import texlib as tl

material = tl.materials.marble(seed=7, veins=3)
