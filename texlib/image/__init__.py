"""Operations on images: border modes, filters, resampling and mipmaps."""

from . import filters, resample
from .border import MODES, Border, border_index, border_mode
from .filters import box, gaussian, gaussian_weights, laplacian, median, sharpen, sobel
from .resample import (
    area_weights,
    linear_weights,
    mipmaps,
    planar_uv,
    resize_bilinear,
    sample_bilinear,
)

__all__ = [
    "MODES",
    "Border",
    "area_weights",
    "border_index",
    "border_mode",
    "box",
    "filters",
    "gaussian",
    "gaussian_weights",
    "laplacian",
    "linear_weights",
    "median",
    "mipmaps",
    "planar_uv",
    "resample",
    "resize_bilinear",
    "sample_bilinear",
    "sharpen",
    "sobel",
]
