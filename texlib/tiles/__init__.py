"""Renders beyond one array and one machine: fields as Dask arrays, filters on them, and
streamed tiled (and MIP-mapped) files. Needs the ``tiles`` extra (Dask, distributed, zarr);
nothing here is imported by ``import texlib`` until it is used."""

from .arrays import field_to_dask, filter_dask, is_dask_array

__all__ = ["field_to_dask", "filter_dask", "is_dask_array"]
