"""Atomic file writes: a temporary file in the target's folder, moved into place when complete."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

__all__ = ["atomic_write"]


@contextmanager
def atomic_write(path: Path | str, suffix: str = ".tmp", mode: int | None = 0o644) -> Iterator[str]:
    """Yield a temporary file name next to ``path``; on a clean exit move it onto ``path``.

    Parameters
    ----------
    path
        Final file. Its folder is created if missing.
    suffix
        Ending of the temporary name (writers that infer the format from it need the real one).
    mode
        Permission bits given to the file before the move (``mkstemp`` makes it private);
        ``None`` leaves them as ``mkstemp`` made them.

    The temporary file is removed if the body raises; a reader never sees a partial ``path``.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=suffix, dir=path.parent)
    os.close(fd)
    try:
        yield tmp
        if mode is not None:
            os.chmod(tmp, mode)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
