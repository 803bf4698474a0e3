"""Write the S175 VERES benchmark files of this folder from the MSS repository (values copied).

Source: ``cybergalactic/MSS`` (MIT licence) @ 736a3d128ccd5ecb3736eba231bbf046de7bdafa,
``HYDRO/vessels_shipx/s175/input.re2`` (VERES 4.02.3 added-resistance output, written by
ShipX) and ``HYDRO/vessels_shipx/s175/S175.shipx_ship`` (the ShipX project archive of the same
run; its ``shipx_geometry.mgf`` holds the hull sections). Usage::

    python convert_s175_veres.py path/to/input.re2 path/to/S175.shipx_ship

Every number written is the text of the source file (no arithmetic); the run settings quoted in
the CSV headers are from the archive's ``input.out`` and ``input.veres``.
"""

from __future__ import annotations

import sys
import zipfile
from pathlib import Path

HERE = Path(__file__).parent
KEEP_HEADINGS = {"0.00", "30.00", "60.00", "90.00", "120.00", "150.00", "180.00"}
KNOTS = {"0.00000": "0", "2.57222": "5", "5.14444": "10", "7.71667": "15", "10.28889": "20"}


def convert_re2(path: Path) -> list[str]:
    lines = path.read_text().splitlines()
    nv, nh, nf = (int(v) for v in lines[8].split())
    rows, i = [], 9
    for _ in range(nv):
        for _ in range(nh):
            vel, head = lines[i].split()
            i += 1
            for _ in range(nf):
                w, fx, _fy, _mz = lines[i].split()
                i += 1
                if head in KEEP_HEADINGS:
                    rows.append(f"{KNOTS[vel]},{vel},{head},{w},{fx}")
    return rows


def convert_mgf(archive: Path) -> list[str]:
    with zipfile.ZipFile(archive) as z:
        name = next(n for n in z.namelist() if n.endswith("shipx_geometry.mgf"))
        lines = [s.strip() for s in z.read(name).decode().splitlines()]
    rows, i = [], 5
    while i < len(lines):
        if not lines[i]:
            i += 1
            continue
        station, x, n = lines[i], lines[i + 1], int(lines[i + 2])
        for j in range(n):
            y, z = lines[i + 3 + j].split()
            rows.append(f"{station},{x},{z},{y}")
        i += 3 + n
    return rows


QTF_HEADER = """\
# S175 container ship, VERES 4.02.3 (SINTEF/MARINTEK strip theory, the code of the route study)
# regular-wave added resistance, as exported by ShipX and stored in cybergalactic/MSS (MIT)
# @ 736a3d128ccd5ecb3736eba231bbf046de7bdafa, HYDRO/vessels_shipx/s175/input.re2.
# Run settings (input.out / input.veres of S175.shipx_ship in the same folder): ordinary strip
# theory, added resistance by "Gerritsma & Beukelman's method" (IADDR 1), viscous roll damping,
# Lpp 175 m, B 25.4 m, T 9.5 m, 24589 t in sea water 1025 kg/m3, g 9.81, LCG 2.55 m aft of Lpp/2,
# r55 = r66 = 42.0 m, r44 8.331 m, VCG 9.55 m; 36 wave periods 2-60 s; 0/5/10/15/20 kn.
# Columns: speed (the file's m/s), heading_veres_deg = VERES heading (0 = head seas, 180 =
# following; MSS read_veres_TF.m: "Veres (0 deg head seas)"), wave frequency, and raw = the
# file's surge value, R_aw / (rho g zeta_a^2 B^2 / Lpp) (MSS read_veres_WD.m multiplies by
# rho g B^2 / Lpp), positive = resistance. Headings 0, 30, ..., 180 kept (file: every 10 deg).
# This is a computed benchmark (strip theory + GB), not a measurement.
"""
OFFSETS_HEADER = """\
# S175 container ship hull sections of the same VERES run: shipx_geometry.mgf inside
# HYDRO/vessels_shipx/s175/S175.shipx_ship of cybergalactic/MSS (MIT)
# @ 736a3d128ccd5ecb3736eba231bbf046de7bdafa. station = the file's section number (24 at the
# aft perpendicular ... 1 forward of the FP), x_m from Lpp/2, positive forward; z_m above the
# baseline; y_m half-breadth. Values copied; points listed top down as in the file.
"""


def main(re2: Path, archive: Path) -> None:
    qtf = convert_re2(re2)
    (HERE / "s175_veres_gb_added_resistance.csv").write_text(
        QTF_HEADER
        + "speed_kn,speed_m_s,heading_veres_deg,omega_rad_s,raw\n"
        + "\n".join(qtf)
        + "\n"
    )
    off = convert_mgf(archive)
    (HERE / "s175_shipx_offsets.csv").write_text(
        OFFSETS_HEADER + "station,x_m,z_m,y_m\n" + "\n".join(off) + "\n"
    )


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]))
