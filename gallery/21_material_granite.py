"""Material: granite

Voronoi crystals of random shade over mottled fBm. Tileable; shown as its base colour beside
its normal map (OpenGL convention).
"""

import texlib as tl

material = tl.materials.granite(seed=5)
