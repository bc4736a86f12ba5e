"""Manhattan and Chebyshev cells

F1 under the Manhattan metric (left half) and the Chebyshev metric (right half), 10 by 10
cells: diamond and square distance contours. The cell borders are drawn where the exact edge
distance (under the same metric) is below 0.03 cells.
"""

import texlib as tl

x, _ = tl.coords()


def cells(metric, norm):
    f1 = tl.voronoi(scale=10, seed=1, metric=metric) / norm
    edge = tl.voronoi(scale=10, seed=1, metric=metric, output="edge")
    return f1 * tl.smoothstep(0.01, 0.03, edge)


field = tl.mix(cells("manhattan", 1.4), cells("chebyshev", 1.0), tl.smoothstep(0.495, 0.505, x))
