"""Raster filling: scanline polygon fill (binary and exact-area), Gouraud triangles, seed fill.

The lecture notes' filling algorithms (docs/lectures.md, "Filling") as OpenCL kernels. All
functions take and return NumPy arrays (they are materialising steps). Pixel ``(r, c)``
covers ``[c, c+1) x [r, r+1)`` in pixel units and its centre is ``(c + 0.5, r + 0.5)``, the
same convention as the field API; vertices are ``(x, y)`` pairs, x to the right, y down.

- :func:`fill_polygon`: the ordered (scanline) fill, span-parallel: one work-item per band of
  rows keeps the band's active edge table, so each row handles only the edges that cross it.
  Binary mode samples pixel centres with the top-left rule (a partition of the plane among
  polygons sharing edges); anti-aliased mode gives the exact area of each pixel covered by
  the filled region (nonzero or even-odd), accumulated in fixed point.
- :func:`fill_triangles`: triangles with per-vertex values, interpolated along edges and
  spans (Gouraud shading), with the same ownership rule.
- :func:`seed_fill`: interior- or boundary-defined seed fill, 4- or 8-connected, by
  connected-component labelling (union-find) in a constant number of passes.
"""

from .polygon import fill_polygon
from .seedfill import seed_fill
from .triangles import fill_triangles

__all__ = ["fill_polygon", "fill_triangles", "seed_fill"]
