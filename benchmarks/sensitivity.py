"""The cost of analytic sensitivities (issue 10, item 3) against one evaluation.

The paper's two-stage example (42 DOF) with four parameters (the upper springs' axial
stiffness, the inclination, the spacing in x, the intermediate mass): one `load` +
`modes()` against `vibiso.sensitivities` of the modes, with the statics, and with the
transmitted forces at 10 frequencies.  `python benchmarks/run.py` runs it as the worker
"sensitivity"; alone: `python benchmarks/sensitivity.py`.
"""

from __future__ import annotations

import json
import statistics
import tempfile
import time
import warnings
from pathlib import Path

import vibiso

EXAMPLE = Path(__file__).resolve().parent.parent / "examples" / "paper_two_stage.toml"
PARAMETERS = {"k": 1.0e7, "beta": 30.0, "x": 1.0, "mi": 500.0}


def parametrised_two_stage() -> str:
    """The two-stage example's text with four of its numbers as parameters."""
    text = EXAMPLE.read_text(encoding="utf-8")
    text = text.replace('stiffness = [1.0e7,', 'stiffness = ["k",')
    text = text.replace('[["x", 30.0]]', '[["x", "beta"]]').replace('[["x", -30.0]]',
                                                                     '[["x", "-beta"]]')
    text = text.replace('point_a = [1.0,', 'point_a = ["x",').replace('point_a = [-1.0,',
                                                                      'point_a = ["-x",')
    text = text.replace('intermediate = { mass = 500.0,', 'intermediate = { mass = "mi",')
    return text + "\n[parameters]\n" + "".join(f"{k} = {v!r}\n" for k, v in PARAMETERS.items())


def _median_ms(call, repeat: int) -> float:
    call()  # warm: imports and first-use plans are not timed
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return 1e3 * statistics.median(times)


def work(quick: bool) -> list[dict]:
    repeat = 5 if quick else 21
    warnings.simplefilter("ignore", vibiso.RepeatedModeWarning)  # its groups of six modes
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "two_stage_parametrised.toml"
        path.write_text(parametrised_two_stage(), encoding="utf-8")
        model = vibiso.ParametrisedModel.read(path)
        values = {"k": 1.1e7}
        freq = [5.0 * n for n in range(1, 11)]
        cases = {
            "load + modes": lambda: vibiso.solve_modes(vibiso.load(path, parameters=values)),
            "sensitivities: modes": lambda: vibiso.sensitivities(model, values=values,
                                                                 static=False),
            "sensitivities: modes + static": lambda: vibiso.sensitivities(model, values=values),
            "sensitivities: + forces at 10 Hz values": lambda: vibiso.sensitivities(
                model, values=values, frequencies_hz=freq, inputs="machine.Fz"),
        }
        records = [{"case": f"sensitivity {name}", "parameters": len(PARAMETERS),
                    "ndof": model.system().ndof, "ms": _median_ms(call, repeat)}
                   for name, call in cases.items()]
    return records


if __name__ == "__main__":
    for record in work(quick=False):
        print(json.dumps(record))
