"""The design report at scale (issue 13): time and file size of `write_report` for the
P3 rafts `models.p3(100)` (1,266 DOF) and `models.p3(1000)` (6,666 DOF), against the
analyses the report contains run on their own through the public API.

Targets: at most 15 MB for any model, and a report time no more than twice that of its
analyses on their own. Both are measured in the same run, each in its own worker process
(its peak memory is its own), on a freshly built model (no solver cache carried over):

- ``report N``: `vibiso.report.write_report(system, path)` with its default limits;
- ``report N analyses``: what the page shows, each by the public call a user would make
  for it, with the same limits: `vibiso.solve_modes(system, n=...)`, `effective_mass`,
  `strain_energy`, `vibiso.solve_static(system)`, `vibiso.check_forcing(system)`,
  one `vibiso.frf` from
  every unit load of the drawn bodies to their DOFs, and `transmitted_summary` for each
  of those unit loads (the summed forces on the foundation the figures draw).

Run alone with ``python benchmarks/report_scale.py [N ...]``; `benchmarks/run.py` runs
it as its workers ``report_100`` and ``report_1000`` and docs/performance.md shows the rows.
"""

from __future__ import annotations

import json
import resource
import sys
import tempfile
import time
import warnings
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

#: The P3 rafts measured: lower mounts of `models.p3`.
SIZES = (100, 1000)
#: The issue's targets.
MAX_MB = 15.0
MAX_RATIO = 2.0
#: Time bound of each worker (s), for benchmarks/run.py.
BOUND = 1500


def _peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def _emit(**record) -> None:
    print(json.dumps(record), flush=True)


def work_report(lower_mounts: int) -> None:
    """Time and size of the whole report (compute, render, write)."""
    import models
    from vibiso.report import write_report

    system = models.p3(lower_mounts)
    with tempfile.TemporaryDirectory() as tmp, warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        path = Path(tmp) / "report.html"
        start = time.perf_counter()
        write_report(system, path)
        seconds = time.perf_counter() - start
        size = path.stat().st_size
    _emit(case=f"report {lower_mounts}", ndof=system.ndof, seconds=seconds,
          size_mb=size / 1e6, warnings=len(seen), peak_mb=_peak_mb())


def work_analyses(lower_mounts: int) -> None:
    """The same analyses, each by its public call, with the report's default limits."""
    import numpy as np

    import models
    import vibiso
    from vibiso.analysis.response import default_frequencies
    from vibiso.report.data import default_max_modes, response_bodies

    system = models.p3(lower_mounts)
    loads_of = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")
    dofs_of = ("x", "y", "z", "rx", "ry", "rz")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vibiso.FrequencyTableWarning)
        start = time.perf_counter()
        plan = vibiso.Plan(system)  # one plan, as the report holds one
        modes = vibiso.solve_modes(system, n=default_max_modes(system), plan=plan)
        vibiso.effective_mass(system, modes, plan=plan)
        vibiso.strain_energy(system, modes, plan=plan)
        vibiso.solve_static(system, plan=plan)
        forcing = vibiso.check_forcing(system, plan=plan)
        freq = default_frequencies(modes.frequencies_hz, [c.forcing.frequency_hz
                                                          for c in forcing])
        bodies = response_bodies(system)
        loads = [f"{b}.{n}" for b in bodies for n in loads_of]
        vibiso.frf(system, freq, loads, [f"{b}.{d}" for b in bodies for d in dofs_of],
                   plan=plan)
        for load in loads:
            vibiso.transmitted_summary(system, freq, load, plan=plan)
        seconds = time.perf_counter() - start
    _emit(case=f"report {lower_mounts} analyses", ndof=system.ndof, seconds=seconds,
          modes=len(modes), loads=len(loads), frequencies=int(np.size(freq)),
          peak_mb=_peak_mb())


#: benchmarks/run.py's workers, each called with its ``quick`` flag (unused here).
WORKERS = {f"report_{n}{part}": (lambda quick, n=n, part=part: (work_analyses if part else
                                                                work_report)(n))
           for n in SIZES for part in ("", "_analyses")}


def target_rows(records: list[dict]) -> list[tuple[str, str, str, bool]]:
    """``(case, target, measured, met)`` rows for docs/performance.md."""
    rows = []
    for n in SIZES:
        report = next((r for r in records if r.get("case") == f"report {n}"), None)
        alone = next((r for r in records if r.get("case") == f"report {n} analyses"), None)
        if report is None:
            continue
        rows.append((f"report of `p3({n})` ({report['ndof']:,} DOF): size", f"<= {MAX_MB:g} MB",
                     f"{report['size_mb']:.1f} MB", report["size_mb"] <= MAX_MB))
        if alone is not None:
            ratio = report["seconds"] / alone["seconds"]
            rows.append((f"report of `p3({n})`: time", f"<= {MAX_RATIO:g}x its analyses alone",
                         f"{report['seconds']:.3g} s (peak {report['peak_mb']:.0f} MB, "
                         f"{report['warnings']} warning(s)); its analyses alone "
                         f"{alone['seconds']:.3g} s ({alone['modes']} modes, "
                         f"{alone['loads']} unit loads, {alone['frequencies']} "
                         f"frequencies): {ratio:.2f}x", ratio <= MAX_RATIO))
    return rows


def main(argv: list[str]) -> None:
    if argv[:1] == ["--worker"]:
        WORKERS[argv[1]](False)
        return
    import subprocess
    for n in [int(a) for a in argv] or SIZES:
        for name in (f"report_{n}", f"report_{n}_analyses"):
            subprocess.run([sys.executable, __file__, "--worker", name], check=True)


if __name__ == "__main__":
    main(sys.argv[1:])
