"""Material: rust

Bare steel (metallic) eaten by raised, rough rust patches. Tileable; shown as its base
colour beside its normal map (OpenGL convention).
"""

import texlib as tl

material = tl.materials.rust(seed=8, amount=0.5)
