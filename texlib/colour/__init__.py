"""Colour and tone on fields: gradient maps (``ramp``), layer blending (``blend``), the
sRGB transfer functions, and tone adjustments (``remap``, ``levels``, ``curve``). Every
function here composes graph nodes, so it fuses into the one kernel of a render, and its
numbers (stop positions, colours, opacity) are kernel arguments."""

from .adjust import curve, levels, remap
from .blend import BLEND_MODES, blend
from .ramp import ramp
from .spaces import linear_to_srgb, srgb_to_linear

__all__ = [
    "BLEND_MODES",
    "blend",
    "curve",
    "levels",
    "linear_to_srgb",
    "ramp",
    "remap",
    "srgb_to_linear",
]
