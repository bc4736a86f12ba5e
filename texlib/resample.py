"""``texlib.resample``: resampling under its first name (it lives in
:mod:`texlib.image.resample`)."""

from .image.resample import (
    area_weights,
    linear_weights,
    mipmaps,
    planar_uv,
    resize_bilinear,
    sample_bilinear,
)

__all__ = [
    "area_weights",
    "linear_weights",
    "mipmaps",
    "planar_uv",
    "resize_bilinear",
    "sample_bilinear",
]
