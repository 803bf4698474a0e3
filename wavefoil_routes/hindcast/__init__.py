"""Hindcast input: readers of ERA5 / ERA-Interim / CMEMS / RESOURCECODE files, along-track
interpolation, and the calibrated synthetic sample.

>>> from wavefoil_routes.hindcast import open_hindcast, sample_along
>>> hc = open_hindcast(["hindcast_samples/*.nc"])                     # doctest: +SKIP
>>> sea = sample_along(hc, lat, lon, time)  # dict of hs, tp, wave_dir_from, ... # doctest: +SKIP
"""

from .readers import SOURCES, VARIABLE_MAPS, Hindcast, open_hindcast
from .track import constant_speed_track, preload, sample_along
from .variables import ATTRS, STANDARD_VARIABLES

__all__ = [
    "ATTRS",
    "SOURCES",
    "STANDARD_VARIABLES",
    "VARIABLE_MAPS",
    "Hindcast",
    "constant_speed_track",
    "open_hindcast",
    "preload",
    "sample_along",
]
