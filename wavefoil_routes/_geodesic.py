"""Positions along geodesic legs in one compiled loop, through the PROJ library pyproj loaded.

``pyproj.Geod.fwd`` solves every point as a direct problem (``geod_direct``): it sets up the
geodesic line through the start point at the azimuth (``geod_lineinit``, the larger part of the
work) and then walks along it (``geod_genposition``). A route's legs are fixed, so
:class:`GeodesicLines` sets up each leg's line once and :func:`positions` walks along them for
many distances in one numba loop, calling the same C functions of the same library pyproj uses
(found in this process's memory map) with the same arguments as ``geod_direct`` -- so the
latitudes, longitudes and azimuths are pyproj's to the last bit (tests/test_route.py checks it)
in about half the time. Where the library cannot be found (not Linux, a build without the
symbols), :func:`lines_for` returns None and the caller uses ``pyproj.Geod.fwd``.
"""

from __future__ import annotations

import ctypes

import numba
import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic

__all__ = ["GeodesicLines", "lines_for", "positions"]

# geodesic.h: GEOD_LATITUDE | GEOD_LONGITUDE | GEOD_AZIMUTH (the outputs geod_direct asks for)
# | GEOD_DISTANCE_IN (which geod_gendirect adds outside arc mode)
_CAPS = (1 << 7) | ((1 << 8) | (1 << 3)) | (1 << 9) | ((1 << 11) | (1 << 0) | (1 << 1))
#: Bytes reserved per C struct (geod_geodesic and geod_geodesicline are about 0.5 kB each).
_STRUCT_BYTES = 4096

_LIB: list = []  # [(library, address of geod_genposition)] once looked up, [None] if absent


def _library():
    if not _LIB:
        found = None
        try:
            import pyproj._geod  # noqa: F401  (loads the library)

            with open("/proc/self/maps") as f:
                paths = {line.split()[-1] for line in f if "libproj" in line.split()[-1]}
            # pyproj's own copy (a wheel bundles it); another package's copy is never taken
            own = [q for q in paths if "pyproj" in q]
            path = own[0] if len(own) == 1 else (next(iter(paths)) if len(paths) == 1 else None)
            if path is not None:
                lib = ctypes.CDLL(path)
                lib.geod_init.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double]
                lib.geod_init.restype = None
                lib.geod_lineinit.argtypes = (
                    [ctypes.c_void_p, ctypes.c_void_p] + [ctypes.c_double] * 3 + [ctypes.c_uint]
                )
                lib.geod_lineinit.restype = None
                found = (lib, ctypes.cast(lib.geod_genposition, ctypes.c_void_p).value)
        except (OSError, AttributeError, ImportError, IndexError):
            found = None
        _LIB.append(found)
    return _LIB[0]


class GeodesicLines:
    """The geodesic lines of a route's legs, set up by PROJ's ``geod_lineinit``.

    Parameters
    ----------
    a, f : float
        Equatorial radius [m] and flattening [-] of the ellipsoid (``pyproj.Geod.a``, ``.f``).
    lat, lon, azimuth : numpy.ndarray
        Start point [deg] and forward azimuth [deg] of each leg.
    """

    def __init__(self, lib, fptr: int, a: float, f: float, lat, lon, azimuth) -> None:
        self._args = (float(a), float(f), *(np.array(x, dtype=float) for x in (lat, lon, azimuth)))
        self.fptr = int(fptr)
        words = _STRUCT_BYTES // 8
        self._geod = np.zeros(words)
        lib.geod_init(self._geod.ctypes.data, float(a), float(f))
        self._lines = np.zeros((len(lat), words))
        for i, (la, lo, az) in enumerate(zip(lat, lon, azimuth, strict=True)):
            lib.geod_lineinit(self._lines[i].ctypes.data, self._geod.ctypes.data, la, lo, az, _CAPS)
        self.address = int(self._lines.ctypes.data)
        self.stride = _STRUCT_BYTES

    def __reduce__(self):
        # addresses are this process's: another process sets its lines up again
        return (lines_for, self._args)


def lines_for(a: float, f: float, lat, lon, azimuth) -> GeodesicLines | None:
    """The legs' lines, or None where PROJ's geodesic functions cannot be called directly."""
    found = _library()
    if found is None:
        return None
    lib, fptr = found
    return GeodesicLines(lib, fptr, a, f, lat, lon, azimuth)


@intrinsic
def _genposition(typingctx, fptr, line, s12, out):
    """``geod_genposition(line, GEOD_NOFLAGS, s12, &out[0], &out[1], &out[2], NULL x 6)``."""
    sig = types.float64(types.intp, types.intp, types.float64, types.intp)

    def codegen(context, builder, signature, args):
        fp, ln, s, o = args
        dbl, vp = ir.DoubleType(), ir.IntType(8).as_pointer()
        fnty = ir.FunctionType(dbl, [vp, ir.IntType(32), dbl] + [vp] * 8)
        fn = builder.inttoptr(fp, fnty.as_pointer())
        outp = builder.inttoptr(o, dbl.as_pointer())
        ptrs = [
            builder.bitcast(builder.gep(outp, [ir.Constant(ir.IntType(64), k)]), vp)
            for k in range(3)
        ]
        null = ir.Constant(vp, None)
        call_args = [builder.inttoptr(ln, vp), ir.Constant(ir.IntType(32), 0), s, *ptrs]
        return builder.call(fn, call_args + [null] * 5)

    return sig, codegen


@numba.njit(cache=True)
def positions(fptr, lines, stride, leg, along):
    """Latitude, longitude [deg] and back azimuth [deg] at ``along`` metres on leg ``leg``.

    The back azimuth is pyproj's (``fwd``'s default ``return_back_azimuth``): the forward
    azimuth at the point turned by 180 degrees as pyproj turns it.
    """
    n = along.size
    lat = np.empty(n)
    lon = np.empty(n)
    azi = np.empty(n)
    tmp = np.empty(3)
    addr = tmp.ctypes.data
    for j in range(n):
        _genposition(fptr, lines + leg[j] * stride, along[j], addr)
        lat[j] = tmp[0]
        lon[j] = tmp[1]
        a = tmp[2]
        azi[j] = a - 180.0 if a > 0 else a + 180.0
    return lat, lon, azi
