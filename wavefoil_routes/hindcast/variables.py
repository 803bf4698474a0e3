"""Names, units and CF attributes of the standard hindcast variables, declared once.

Every reader converts its source to these variables and conventions:

========================  ========  ==========================================================
name                      unit      meaning
========================  ========  ==========================================================
``hs``                    m         significant wave height Hm0 = 4 sqrt(m0), total sea
``tp``                    s         peak period; converted from a mean period under the PM
                                    spectrum when the source has none (``period_kind``)
``wave_dir_from``         deg       mean wave direction the waves come FROM, clockwise from
                                    true north, in [0, 360)
``wind_speed``            m/s       10 m wind speed
``wind_dir_from``         deg       direction the 10 m wind comes FROM, clockwise from true
                                    north, in [0, 360)
========================  ========  ==========================================================
"""

from __future__ import annotations

__all__ = ["WAVE_VARIABLES", "WIND_VARIABLES", "STANDARD_VARIABLES", "ATTRS"]

WAVE_VARIABLES = ("hs", "tp", "wave_dir_from")
WIND_VARIABLES = ("wind_speed", "wind_dir_from")
STANDARD_VARIABLES = WAVE_VARIABLES + WIND_VARIABLES

ATTRS: dict[str, dict[str, str]] = {
    "hs": {
        "units": "m",
        "long_name": "significant height of combined wind waves and swell (Hm0)",
        "standard_name": "sea_surface_wave_significant_height",
    },
    "tp": {
        "units": "s",
        "long_name": "peak wave period",
        "standard_name": "sea_surface_wave_period_at_variance_spectral_density_maximum",
    },
    "wave_dir_from": {
        "units": "degree",
        "long_name": "mean wave direction, coming from, clockwise from true north",
        "standard_name": "sea_surface_wave_from_direction",
    },
    "wind_speed": {
        "units": "m s-1",
        "long_name": "10 metre wind speed",
        "standard_name": "wind_speed",
    },
    "wind_dir_from": {
        "units": "degree",
        "long_name": "10 metre wind direction, coming from, clockwise from true north",
        "standard_name": "wind_from_direction",
    },
}
