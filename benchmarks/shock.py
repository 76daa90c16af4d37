"""Shock benchmark (issue 11): a 2,000-step shock run against one harmonic sweep of 2,000
frequencies on the same model, both timed in the same process.

    python benchmarks/shock.py [--quick]      # prints one JSON line per case and a table

`run.py` runs it as the worker "shock"; :func:`rows` gives the rows of its table.

* the rafted example (12 DOF): a 15 g, 11 ms half-sine, 2,000 steps of T/100;
* P3 (6,666 DOF, 2,200 isolators, loss factor 0.1 and rubber tables): a 15 g,
  100 ms half-sine, 2,000 steps of 0.25 ms, on the 66 modes below 10 Hz (the
  suspension modes of the raft and the ten machines) with the static
  correction for the rest.

The eigen-solution is timed on its own (``modes_s``) and handed to the run
(``shock_s`` is the integration and its outputs).

The sweep is ``transmitted_forces`` for one unit load over 2,000 log-spaced
frequencies (the dense or modal path the dispatch chooses).
"""

from __future__ import annotations

import json
import sys
import time
import warnings
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

STEPS = 2000


def _case(name: str, system, pulse, step: float, load: str, basis_fmax_hz=None) -> dict:
    import vibiso
    from vibiso.analysis.shock import shock_response

    start = time.perf_counter()
    modes = vibiso.solve_modes(system, fmax=basis_fmax_hz)
    modes_s = time.perf_counter() - start
    start = time.perf_counter()
    result = shock_response(system, pulse, "z", end_s=STEPS * step * (1 - 1e-9),
                            time_step_s=step, modes=modes)
    shock_s = time.perf_counter() - start
    freq = np.geomspace(1.0, 1000.0, STEPS)
    start = time.perf_counter()
    sweep = vibiso.transmitted_forces(system, freq, load)
    sweep_s = time.perf_counter() - start
    record = {"case": f"shock {name}", "dof": system.ndof, "steps": len(result.times_s) - 1,
              "shock_s": shock_s, "modes_s": modes_s, "sweep_s": sweep_s,
              "ratio": shock_s / sweep_s, "method": result.method,
              "sweep_method": sweep.response.method if hasattr(sweep, "response") else ""}
    print(json.dumps(record), flush=True)
    return record


def work(quick: bool) -> list[dict]:
    """Both cases (P3 only without ``quick``)."""
    import models
    import vibiso
    from vibiso.model.pulses import Pulse

    warnings.simplefilter("ignore", vibiso.VibisoWarning)
    rafted = vibiso.load(models.EXAMPLES / "paper_rafted.toml")
    out = [_case("rafted", rafted, Pulse("half-sine", 15, 0.011), 0.011 / 100, "machine.Fz")]
    if not quick:
        out.append(_case("P3", models.p3(), Pulse("half-sine", 15, 0.1), 0.1 / 400, "M1.Fz",
                         basis_fmax_hz=10.0))
    return out


def rows(records: list[dict]) -> list[str]:
    """Markdown rows: case, DOF, integrator, shock run, sweep, ratio."""
    out = ["| case | DOF | integrator | modes | 2,000-step shock | 2,000-frequency sweep "
           "| ratio (shock / sweep) |", "|---|---|---|---|---|---|---|"]
    for r in records:
        if str(r.get("case", "")).startswith("shock ") and "shock_s" in r:
            out.append(f"| {r['case']} | {r['dof']} | {r['method']} | {r['modes_s']:.3g} s "
                       f"| {r['shock_s']:.3g} s | {r['sweep_s']:.3g} s | {r['ratio']:.2f} |")
    return out


if __name__ == "__main__":
    for line in rows(work("--quick" in sys.argv)):
        print(line)
