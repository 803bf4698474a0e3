"""Shared CLI helpers: output formats and option types."""

from __future__ import annotations

from enum import Enum

import pandas as pd
import typer


class TableFormat(str, Enum):
    """How a command prints a table."""

    table = "table"
    csv = "csv"


def emit(df: pd.DataFrame, fmt: TableFormat | str = TableFormat.table, float_format: str = "%.6g"):
    """Print a DataFrame to stdout as an aligned table or as CSV (no index)."""
    fmt = TableFormat(fmt)
    if fmt is TableFormat.csv:
        typer.echo(df.to_csv(index=False, float_format=float_format), nl=False)
    else:
        typer.echo(df.to_string(index=False))
