"""Colour and tone on fields: gradient maps (``ramp``), layer blending (``blend``), the
sRGB transfer functions, and tone adjustments (``remap``, ``levels``, ``curve``). Every
function here composes graph nodes, so it fuses into the one kernel of a render, and its
numbers (stop positions, colours, opacity) are kernel arguments."""

from .adjust import curve, levels, normalize, remap
from .blend import BLEND_MODES, blend
from .hsv import hsv_adjust, hsv_to_rgb, rgb_to_hsv
from .ramp import ramp
from .spaces import linear_to_srgb, srgb_to_linear

__all__ = [
    "BLEND_MODES",
    "blend",
    "curve",
    "hsv_adjust",
    "hsv_to_rgb",
    "levels",
    "linear_to_srgb",
    "normalize",
    "ramp",
    "remap",
    "rgb_to_hsv",
    "srgb_to_linear",
]
