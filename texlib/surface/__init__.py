"""Surfaces from height fields: normal maps, ambient occlusion, curvature, PBR materials."""

from .relief import CONVENTIONS, NORMAL_METHODS, ambient_occlusion, curvature, normal_map

__all__ = ["CONVENTIONS", "NORMAL_METHODS", "ambient_occlusion", "curvature", "normal_map"]
