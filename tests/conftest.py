"""Shared fixtures.

``shared`` points at the project's ../shared folder (reference data for developers and CI). The
product never reads it; tests that need it skip with a reason when it is absent.
"""

from __future__ import annotations

from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared"
CONFIGS = REPO / "configs"


@pytest.fixture(scope="session")
def shared() -> Path:
    """The ../shared folder, or skip the test when it is not there."""
    if not (SHARED / "reference").is_dir():
        pytest.skip(f"reference data not available: {SHARED / 'reference'} is absent")
    return SHARED


@pytest.fixture(scope="session")
def configs() -> Path:
    """The repository's configs/ folder."""
    return CONFIGS
