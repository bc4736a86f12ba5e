"""Material: cobblestone

Voronoi stones domed by F2 - F1, dark earth in the gaps. Tileable; shown as its base colour,
its normal map (OpenGL convention) and lit on a sphere.
"""

import texlib as tl

material = tl.materials.cobblestone(seed=4)
