"""``texlib.filters``: the image filters under their first name (they live in
:mod:`texlib.image.filters`; border modes in :mod:`texlib.image.border`)."""

from .image.border import MODES, Border, border_index, border_mode
from .image.filters import box, gaussian, gaussian_weights, laplacian, median, sharpen, sobel

__all__ = [
    "MODES",
    "Border",
    "border_index",
    "border_mode",
    "box",
    "gaussian",
    "gaussian_weights",
    "laplacian",
    "median",
    "sharpen",
    "sobel",
]
