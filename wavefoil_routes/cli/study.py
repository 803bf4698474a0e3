"""Top-level study commands: `run`, `sweep`, `summary`, `plot`."""

from __future__ import annotations

import typer


def register(app: typer.Typer) -> None:
    """Add the study commands to the top-level app."""
