"""Material: cobblestone

Voronoi stones domed by F2 - F1, dark earth in the gaps. Tileable; shown as its base colour
beside its normal map (OpenGL convention).
"""

import texlib as tl

material = tl.materials.cobblestone(seed=4)
