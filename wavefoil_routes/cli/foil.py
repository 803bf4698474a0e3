"""`wavefoil-routes foil ...`: static section coefficients, force models on a pitching foil."""

from __future__ import annotations

import typer

from ..errors import UserInputError
from ..registry import LEISHMAN_BEDDOES, QUASI_STATIC, SECTION_FORCE_MODELS
from ._common import MultiValueCommand, TableFormat, emit

app = typer.Typer(
    no_args_is_help=True,
    help="Foil section data and force models (quasi-static, Leishman-Beddoes dynamic stall).",
)

_AIRFOIL_HELP = "Packaged section name (naca0015) or CSV file with columns alpha_deg, cl, cd."
_RE_HELP = "Reynolds number of the packaged table (interpolated in log Re; default 1e7)."
_AR_HELP = "Effective aspect ratio for the Helmbold finite-span correction (default: 2-D)."


#: Foil force model of ``foil oscillate`` (the names of the model registry).
ForceModel = SECTION_FORCE_MODELS.enum("ForceModel")


def _oscillate_quasi_static(alpha, q, speed_m_s, dt, chord_m, section, ar):
    from ..foil.quasi_static import quasi_static

    out = quasi_static(alpha, speed_m_s, section, ar)
    return out.cl, out.cd, out.cn, out.cc


def _oscillate_leishman_beddoes(alpha, q, speed_m_s, dt, chord_m, section, ar):
    from ..foil.leishman_beddoes import leishman_beddoes

    out = leishman_beddoes(alpha, speed_m_s, dt, chord_m, section, ar, pitch_rate_rad_s=q)
    return tuple(x[:, 0] for x in (out.cl, out.cd, out.cn, out.cc))


#: Thrust model name -> ``(alpha, q, U, dt, c, section, AR) -> (cl, cd, cn, cc)`` histories.
OSCILLATE = {
    QUASI_STATIC.name: _oscillate_quasi_static,
    LEISHMAN_BEDDOES.name: _oscillate_leishman_beddoes,
}


def _aspect_ratio(value: float | None) -> float:
    import numpy as np

    if value is None:
        return np.inf
    if not value > 0:
        raise UserInputError(f"--aspect-ratio must be > 0 (got {value})")
    return float(value)


@app.command("coefficients", cls=MultiValueCommand)
def coefficients(
    alpha_deg: list[float] = typer.Option(
        None, "--alpha-deg", help="One or more angles of attack [deg]: --alpha-deg -10 0 10 30"
    ),
    airfoil: str = typer.Option("naca0015", "--airfoil", help=_AIRFOIL_HELP),
    re: float = typer.Option(None, "--re", help=_RE_HELP),
    aspect_ratio: float = typer.Option(None, "--aspect-ratio", help=_AR_HELP),
    fmt: TableFormat = typer.Option(TableFormat.table, "--format", help="Output format."),
) -> None:
    """Static section coefficients: columns alpha_deg, cl, cd, cn, cc (cc + towards the LE)."""
    import numpy as np
    import pandas as pd

    from ..foil.airfoil import load_section
    from ..foil.quasi_static import quasi_static

    if not alpha_deg:
        raise UserInputError("give one or more angles after --alpha-deg, e.g. --alpha-deg 0 10 30")
    a_deg = np.asarray(alpha_deg, dtype=float)
    if not np.all(np.isfinite(a_deg)):
        raise UserInputError("--alpha-deg: values must be finite")
    section = load_section(airfoil, re)
    out = quasi_static(np.deg2rad(a_deg), None, section, _aspect_ratio(aspect_ratio))
    emit(
        pd.DataFrame({"alpha_deg": a_deg, "cl": out.cl, "cd": out.cd, "cn": out.cn, "cc": out.cc}),
        fmt,
    )


@app.command("oscillate")
def oscillate(
    model: ForceModel = typer.Option(..., "--model", help="Force model."),
    mean_deg: float = typer.Option(..., "--mean-deg", help="Mean angle of attack [deg]."),
    amplitude_deg: float = typer.Option(..., "--amplitude-deg", min=0, help="Amplitude [deg]."),
    reduced_frequency: float = typer.Option(
        ..., "--reduced-frequency", help="k = omega c / (2 U) [-]."
    ),
    chord_m: float = typer.Option(..., "--chord-m", help="Chord [m]."),
    speed_m_s: float = typer.Option(..., "--speed-m-s", help="Inflow speed [m/s]."),
    cycles: int = typer.Option(6, "--cycles", min=1, max=1000, help="Cycles simulated."),
    all_cycles: bool = typer.Option(False, "--all-cycles", help="Print every cycle, not the last."),
    steps_per_cycle: int = typer.Option(
        720, "--steps-per-cycle", min=16, max=100_000, help="Time steps per cycle."
    ),
    airfoil: str = typer.Option("naca0015", "--airfoil", help=_AIRFOIL_HELP),
    re: float = typer.Option(None, "--re", help=_RE_HELP),
    aspect_ratio: float = typer.Option(None, "--aspect-ratio", help=_AR_HELP),
    fmt: TableFormat = typer.Option(TableFormat.table, "--format", help="Output format."),
) -> None:
    """Sinusoidal pitch about the quarter chord, alpha = M + A sin(omega t).

    Columns time_s, alpha_deg, cl, cd, cn, cc; the last cycle only unless --all-cycles.
    """
    import numpy as np
    import pandas as pd

    from ..foil.airfoil import load_section

    for name, v in (("--chord-m", chord_m), ("--speed-m-s", speed_m_s)):
        if not (np.isfinite(v) and v > 0):
            raise UserInputError(f"{name} must be > 0 (got {v})")
    if not (np.isfinite(reduced_frequency) and reduced_frequency > 0):
        raise UserInputError(f"--reduced-frequency must be > 0 (got {reduced_frequency})")
    section = load_section(airfoil, re)
    omega = 2.0 * reduced_frequency * speed_m_s / chord_m
    period = 2.0 * np.pi / omega
    dt = period / steps_per_cycle
    n = cycles * steps_per_cycle
    t = np.arange(n + 1) * dt
    alpha = np.deg2rad(mean_deg + amplitude_deg * np.sin(omega * t))
    q = np.deg2rad(amplitude_deg) * omega * np.cos(omega * t)
    run = OSCILLATE[model.value]
    cols = run(alpha, q, speed_m_s, dt, chord_m, section, _aspect_ratio(aspect_ratio))
    keep = slice(None) if all_cycles else slice(n - steps_per_cycle, n + 1)
    df = pd.DataFrame(
        {
            "time_s": t[keep],
            "alpha_deg": np.rad2deg(alpha[keep]),
            "cl": cols[0][keep],
            "cd": cols[1][keep],
            "cn": cols[2][keep],
            "cc": cols[3][keep],
        }
    )
    emit(df, fmt)
