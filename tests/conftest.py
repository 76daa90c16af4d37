"""Shared fixtures: the paper's three example systems, loaded from examples/."""

from pathlib import Path

import pytest

import vibiso

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


@pytest.fixture(scope="session")
def single_stage() -> vibiso.System:
    return vibiso.load(EXAMPLES / "paper_single_stage.toml")


@pytest.fixture(scope="session")
def two_stage() -> vibiso.System:
    return vibiso.load(EXAMPLES / "paper_two_stage.toml")


@pytest.fixture(scope="session")
def rafted() -> vibiso.System:
    return vibiso.load(EXAMPLES / "paper_rafted.toml")


@pytest.fixture(params=["single_stage", "two_stage", "rafted"])
def paper_system(request: pytest.FixtureRequest) -> vibiso.System:
    return request.getfixturevalue(request.param)
