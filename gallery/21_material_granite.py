"""Material: granite

Voronoi crystals of random shade over mottled fBm. Tileable; shown as its base colour, its
normal map (OpenGL convention) and lit on a sphere.
"""

import texlib as tl

material = tl.materials.granite(seed=5)
