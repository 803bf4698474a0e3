"""The model registry: every registered name is implemented, and its readers agree with it."""

from __future__ import annotations

import importlib

import pytest

from wavefoil_routes.config import HindcastConfig, StudyConfig
from wavefoil_routes.errors import UserInputError
from wavefoil_routes.registry import HINDCAST_SOURCES, THRUST_MODELS


@pytest.mark.parametrize("registry", [THRUST_MODELS, HINDCAST_SOURCES], ids=lambda r: r.kind)
def test_every_name_is_implemented(registry):
    """Each entry's ``implementation`` names an object that exists."""
    for info in registry.values():
        module, _, name = info.implementation.partition(":")
        assert getattr(importlib.import_module(module), name) is not None, info.name


def test_thrust_models_have_force_functions_and_table_labels():
    """The force functions are callable; the CLI choices are exactly the registered names."""
    from wavefoil_routes.cli.foil import ForceModel
    from wavefoil_routes.cli.tables import ThrustModelOption

    for info in THRUST_MODELS.values():
        module, _, name = info.implementation.partition(":")
        assert callable(getattr(importlib.import_module(module), name))
    from wavefoil_routes.cli.foil import OSCILLATE
    from wavefoil_routes.registry import SECTION_FORCE_MODELS, TWO_WAY

    assert [m.value for m in ThrustModelOption] == list(THRUST_MODELS.names)
    # foil oscillate runs the section force laws on prescribed motions; two-way couples the ship
    assert [m.value for m in ForceModel] == list(SECTION_FORCE_MODELS.names)
    assert set(OSCILLATE) == set(SECTION_FORCE_MODELS.names)
    assert set(THRUST_MODELS.names) == set(SECTION_FORCE_MODELS.names) | {TWO_WAY.name}


def test_every_hindcast_source_has_a_variable_map():
    """The readers map the raw variables of each registered source, and of no other."""
    from wavefoil_routes.hindcast.readers import VARIABLE_MAPS

    assert set(VARIABLE_MAPS) == set(HINDCAST_SOURCES.names)


def test_unknown_names_are_errors_listing_the_valid_ones():
    """A wrong name, in the registry, the config or the table build, names the valid ones."""
    with pytest.raises(UserInputError, match="unknown thrust model 'lb'.*quasi-static"):
        THRUST_MODELS.check("lb")
    with pytest.raises(UserInputError, match="unknown thrust model.*lb.*leishman-beddoes"):
        THRUST_MODELS.check_all(["quasi-static", "lb"])
    assert THRUST_MODELS.check_all(["leishman-beddoes"]) == ("leishman-beddoes",)
    with pytest.raises(ValueError, match="'quasi-static', 'leishman-beddoes' or 'two-way'"):
        StudyConfig.model_validate(
            {
                "ship": "s.yaml",
                "routes_file": "r.yaml",
                "routes": [{"route": "A"}],
                "brake_power_kw": [2150],
                "hindcast": {"files": ["x.nc"]},
                "window": {"start": "2020-01-01", "end": "2021-01-01"},
                "thrust_models": ["lb"],
            }
        )
    with pytest.raises(ValueError, match="'auto', 'era5'"):
        HindcastConfig(files=["x.nc"], source="era6")
