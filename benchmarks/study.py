"""The design-study benchmark (issue 10): the parametrised two-stage example, four
parameters, optimised from three starting points (examples/studies/two_stage_optimise.toml).

Reports the number of design evaluations and the time per evaluation against one
`vibiso.load` + `modes()` of the same model, both measured in the same run.
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MODEL = ROOT / "examples" / "studies" / "two_stage.toml"
STUDY = ROOT / "examples" / "studies" / "two_stage_optimise.toml"


def measure(quick: bool = False, gradients: str = "auto") -> dict:
    """One record: evaluations, seconds per evaluation, seconds per load + modes, ratio.

    ``gradients="differences"`` runs the same study with finite-difference gradients.
    """
    import dataclasses

    import vibiso
    from vibiso.study import optimise, read_study

    model = vibiso.ParametrisedModel.read(MODEL)
    study = read_study(STUDY)
    study = dataclasses.replace(study, optimise=dataclasses.replace(study.optimise,
                                                                    gradients=gradients))
    repeat = 5 if quick else 21
    single = []
    for _ in range(repeat):
        start = time.perf_counter()
        vibiso.solve_modes(vibiso.load(MODEL))
        single.append(time.perf_counter() - start)
    start = time.perf_counter()
    result = optimise(model, study)
    seconds = time.perf_counter() - start
    per = seconds / result.evaluations
    base = statistics.median(single)
    return {"case": "study optimise" + ("" if gradients == "auto" else f" ({gradients})"),
            "evaluations": result.evaluations, "seconds": seconds,
            "seconds_per_evaluation": per, "load_modes_seconds": base, "ratio": per / base,
            "starts": len(result.solves), "parameters": len(result.parameters),
            "ndof": model.system().ndof, "method": result.method,
            "objective_start": result.start.objective, "objective_optimum": result.best.objective}


def row(record: dict) -> str:
    """The benchmark table's row for the record."""
    return (f"| design study: two-stage example, {record['parameters']} parameters, "
            f"{record['method']} | - | {record['evaluations']} evaluations in "
            f"{record['seconds']:.1f} s; {1e3 * record['seconds_per_evaluation']:.1f} ms per "
            f"evaluation = {record['ratio']:.2f} x one load + modes() "
            f"({1e3 * record['load_modes_seconds']:.1f} ms) | - |")


if __name__ == "__main__":
    import json

    print(json.dumps(measure()))
    print(json.dumps(measure(gradients="differences")))
