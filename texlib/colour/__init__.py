"""Colour on fields: gradient maps (``ramp``), layer blending (``blend``) and the sRGB
transfer functions. Every function here composes graph nodes, so it fuses into the one
kernel of a render, and its numbers (stop positions, colours, opacity) are kernel
arguments."""

from .blend import BLEND_MODES, blend
from .ramp import ramp
from .spaces import linear_to_srgb, srgb_to_linear

__all__ = ["BLEND_MODES", "blend", "linear_to_srgb", "ramp", "srgb_to_linear"]
