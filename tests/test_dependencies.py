"""The lowest-versions CI run (.ci/lowest-requirements.txt) pins exactly the lower
bounds pyproject.toml declares, so the declared range is what CI tests."""

import re
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _lower_bounds():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    specs = list(project["dependencies"])
    extras = project["optional-dependencies"]
    for extra in ("report", "plot", "uff"):
        specs += extras[extra]
    specs += [s for s in extras["test"] if s.split(">=")[0] in ("pytest", "hypothesis")]
    bounds = {}
    for spec in specs:
        name, _, version = spec.partition(">=")
        assert version, f"{spec}: every dependency declares a lower bound"
        bounds[name.strip().lower()] = version.strip()
    return bounds


def _pins():
    pins = {}
    for line in (ROOT / ".ci" / "lowest-requirements.txt").read_text().splitlines():
        line = line.split("#")[0].strip()
        if line:
            name, version = line.split("==")
            pins[name.lower()] = version
    return pins


def _same(bound, pin):
    def parts(v):
        return [int(p) for p in re.findall(r"\d+", v)]
    a, b = parts(bound), parts(pin)
    n = max(len(a), len(b))
    return a + [0] * (n - len(a)) == b + [0] * (n - len(b))


def test_lowest_pins_are_the_declared_lower_bounds():
    bounds, pins = _lower_bounds(), _pins()
    for name, bound in bounds.items():
        assert name in pins, f"{name} is not pinned in .ci/lowest-requirements.txt"
        assert _same(bound, pins[name]), f"{name}: declared >={bound}, CI pins {pins[name]}"
