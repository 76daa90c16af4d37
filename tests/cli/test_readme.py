"""The README's "Use" section shows every subcommand once, and each command in it runs."""

import csv
import io
import json
import re
import shlex
from pathlib import Path

import pytest

from vibiso.cli import COMMANDS, main

ROOT = Path(__file__).resolve().parents[2]


def _use_commands() -> list[list[str]]:
    readme = (ROOT / "README.md").read_text()
    section = readme.split("## Use\n", 1)[1].split("\n## ", 1)[0]
    commands = []
    for block in re.findall(r"```sh\n(.*?)```", section, flags=re.S):
        text = block.replace("\\\n", " ")
        commands += [shlex.split(line, comments=True) for line in text.splitlines()
                     if line.strip()]
    return commands


def _subcommands() -> list[str]:
    """The subcommands that the modules of cli.COMMANDS register."""
    import argparse

    sub = argparse.ArgumentParser().add_subparsers()
    for module in COMMANDS:
        module.register(sub)
    return list(sub.choices)


def test_the_use_section_shows_every_subcommand():
    shown = {argv[1] for argv in _use_commands()}
    assert set(_subcommands()) <= shown, set(_subcommands()) - shown
    assert all(argv[0] == "vibiso" for argv in _use_commands())


@pytest.mark.parametrize("argv", [argv for argv in _use_commands()
                                  if argv[1] not in ("report", "plot", "export")],
                         ids=lambda argv: " ".join(argv[1:3]))
def test_each_analysis_command_of_the_use_section_runs(monkeypatch, capsys, tmp_path, argv):
    monkeypatch.chdir(tmp_path)  # what a command writes (optimise -o best.toml) lands here
    argv = [str(ROOT / a) if a.startswith("examples/") else a for a in argv]
    assert main(argv[1:]) == 0
    out = capsys.readouterr().out
    assert len(out.splitlines()) >= 2
    assert not re.search(r"\bnan\b", out)


#: The command (and option) that reaches each public analysis of vibiso.__all__.
ROUTES = {
    "solve_modes": "modes", "effective_mass": "modes --effective-mass",
    "strain_energy": "report",  # the page's strain-energy heat map
    "frf": "frf", "transmitted_forces": "transmitted",
    "transmitted_summary": "transmitted --summary", "solve_static": "static",
    "check_forcing": "forcing", "load_response": "response",
    "unbalance_response": "unbalance", "order_response": "orders",
    "base_motion_response": "base --at",
    "acceleration_transmissibility": "base", "random_response": "random",
    "foundation_response": "foundation", "insertion_loss": "insertion-loss",
    "rigid_insertion_loss": "insertion-loss --rigid",
    # the foundations of a model file's [foundation] type = "springs" / "infinite_plate"
    "springs_foundation": "foundation", "plate_foundation": "foundation",
    "frame_energy": "decoupling --frame", "purity": "decoupling --frame",
    "principal_axes": "decoupling", "frame_axes": "decoupling --frame",
    "torque_roll_axis": "decoupling --torque-axis", "elastic_centre": "decoupling",
    "check_decoupling": "decoupling", "sensitivities": "sensitivities",
    "shock_response": "shock --pulse", "run_shock_cases": "shock",
    "shock_response_spectrum": "srs", "response_spectrum_check": "spectrum-check",
    "combine_modes": "spectrum-check --combination",
}


def test_every_public_analysis_has_a_command():
    import inspect

    import vibiso

    analyses = {name for name in vibiso.__all__ if inspect.isfunction(getattr(vibiso, name))
                and getattr(vibiso, name).__module__.startswith(("vibiso.analysis",
                                                                  "vibiso.engine.modes"))}
    assert analyses == set(ROUTES)
    readme = " ".join(" ".join(argv) for argv in _use_commands())
    for route in ROUTES.values():
        command, *option = route.split()
        assert command in _subcommands()
        assert f"vibiso {command}" in readme and all(o in readme for o in option), route


EXAMPLES = sorted((ROOT / "examples").glob("*.toml"))


def _argv(command: str, example: Path) -> list[str]:
    import vibiso

    system = vibiso.load(example)
    first = system.bodies[0].name
    grounded = next(iso.name for iso in system.isolators if iso.grounded)
    load = ["--input", f"{first}.Fz"]
    return {
        "modes": ["--effective-mass"], "static": [], "forcing": [],
        "frf": [*load, "--output", f"{first}.z", "--freq", "0:200:11"],
        "transmitted": [*load, "--freq", "0:200:11", "--summary"],
        "response": ["--force", f"{first}:0.1,0.2,0.3:1,2,3", "--freq", "0:200:11"],
        "unbalance": ["--unbalance", f"{first}:0,0,0:0,1,0:0.1", "--speed", "100:3000:7"],
        "orders": ["--order", f"2:{first}:0,0,100:50,0,0", "--speed", "100:3000:7"],
        "base": ["--freq", "1:200:11", "--at", f"{grounded}:0,0,1"],
        "random": ["--freq", "1:200:41", "--psd", "0.01", "--acceleration", "0,0,1,0,0,0"],
        "insertion-loss": [*load, "--freq", "1:200:11", "--rigid"],
    }[command]


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda p: p.stem)
@pytest.mark.parametrize("command", ["modes", "static", "forcing", "frf", "transmitted",
                                     "response", "unbalance", "orders", "base", "random",
                                     "insertion-loss"])
@pytest.mark.parametrize("fmt", ["--json", "--csv"])
def test_every_command_on_every_example_writes_its_format(capsys, example, command, fmt):
    assert main([command, str(example), *_argv(command, example), fmt]) == 0
    out = capsys.readouterr().out
    if fmt == "--json":
        def reject(constant):
            raise AssertionError(f"not strict JSON: {constant}")

        data = json.loads(out, parse_constant=reject)
        assert data["type"]
        assert ("method" in data) == (command not in ("static", "forcing"))  # theirs per item
    else:
        rows = list(csv.reader(io.StringIO(out)))
        assert len({len(row) for row in rows}) == 1   # every row as long as the header
        assert len(rows) >= 2 or command == "forcing"
