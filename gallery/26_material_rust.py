"""Material: rust

Bare steel (metallic) eaten by raised, rough rust patches. Tileable; shown as its base
colour, its normal map (OpenGL convention) and lit on a sphere.
"""

import texlib as tl

material = tl.materials.rust(seed=8, amount=0.5)
