"""Manhattan and Chebyshev cells

F1 under the Manhattan metric (left half) and the Chebyshev metric (right half), 10 by 10
cells: diamond and square distance contours.
"""

import texlib as tl

x, _ = tl.coords()
manhattan = tl.voronoi(scale=10, seed=1, metric="manhattan") / 1.4
chebyshev = tl.voronoi(scale=10, seed=1, metric="chebyshev")
field = tl.mix(manhattan, chebyshev, tl.smoothstep(0.495, 0.505, x))
