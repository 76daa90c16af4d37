"""vibiso's benchmarks: `python benchmarks/run.py` writes docs/performance.md.

Every timing is reported next to the straightforward baseline (baseline.py:
the full dynamic stiffness and a dense solve at each frequency) measured in
the same run, as a ratio. Each case runs in its own process so that its peak
memory (ru_maxrss) is its own. Where the baseline would take too long it is
timed on fewer frequencies and scaled to the full count (the table says so).
"""

from __future__ import annotations

import argparse
import json
import platform
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
DOCS = HERE.parent / "docs"

# name: (model, what, frequencies for vibiso, frequencies for the baseline)
CASES = {
    "P1": ("p1()", "forces", 10_000, 10_000),
    "P2": ("p2()", "forces", 10_000, 200),
    "P3 modes": ("p3()", "modes", 60, 0),
    "P3": ("p3()", "summed", 2_000, 2),
}
SCALING = [10, 30, 100, 300, 1000, 3000, 10000]


def _peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def run_case(model: str, what: str, count: int, baseline_count: int) -> dict:
    import baseline
    import models

    system = eval(model, vars(models))  # our own generator expressions, not user input
    load = f"{system.bodies[0].name}.Fz"
    out = {"ndof": system.ndof, "isolators": len(system.isolators)}
    if what == "modes":
        start = time.perf_counter()
        modes = system.modes(n=count)
        out.update(seconds=time.perf_counter() - start, method="sparse shift-invert",
                   lowest_hz=float(modes.frequencies_hz[0]), peak_mb=_peak_mb())
        return out
    freq = np.geomspace(1.0, 1000.0, count)
    start = time.perf_counter()
    result = system.transmitted_forces(freq, load)
    if what == "summed":
        result.summed_magnitude("Fz")
    out.update(seconds=time.perf_counter() - start, method=result.method, peak_mb=_peak_mb())
    if baseline_count:
        sample = np.geomspace(1.0, 1000.0, baseline_count)
        start = time.perf_counter()
        reference = baseline.transmitted_forces(system, sample, load)
        out["baseline_seconds"] = (time.perf_counter() - start) * count / baseline_count
        out["baseline_frequencies"] = baseline_count
        check = system.transmitted_forces(sample, load).values
        out["max_relative_difference"] = float(np.abs(check - reference).max()
                                               / np.abs(reference).max())
    return out


def run_scaling(lower_mounts: int, count: int = 20) -> dict:
    import models

    system = models.raft_system(10, 10, lower_mounts, 5000.0, 60000.0, two_stage_lower=True)
    freq = np.geomspace(1.0, 1000.0, count)
    system.transmitted_forces(freq[:1], "M1.Fz")  # plans and caches, not timed
    start = time.perf_counter()
    result = system.transmitted_forces(freq, "M1.Fz")
    return {"ndof": system.ndof, "lower_mounts": lower_mounts, "method": result.method,
            "seconds_per_frequency": (time.perf_counter() - start) / count,
            "peak_mb": _peak_mb()}


def _in_process(args: list[str]) -> dict:
    done = subprocess.run([sys.executable, __file__, *args], capture_output=True, text=True,
                          check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def _machine() -> str:
    import numpy
    import scipy

    import vibiso

    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import os
    return (f"{cpu}, {os.cpu_count()} cores; Python {platform.python_version()}, "
            f"numpy {numpy.__version__}, scipy {scipy.__version__}, vibiso {vibiso.__version__}")


def write_report(cases: dict, scaling: list[dict]) -> None:
    rows = []
    for name, r in cases.items():
        base = r.get("baseline_seconds")
        ratio = f"{base / r['seconds']:.0f}x" if base else "-"
        note = ("" if not base or r["baseline_frequencies"] == CASES[name][2] else
                f" (timed on {r['baseline_frequencies']} frequencies, scaled)")
        diff = f"{r['max_relative_difference']:.1e}" if "max_relative_difference" in r else "-"
        rows.append(f"| {name} | {r['ndof']} | {r['method']} | {r['seconds']:.3g} s | "
                    f"{f'{base:.3g} s' if base else '-'}{note} | {ratio} | {r['peak_mb']:.0f} MB "
                    f"| {diff} |")
    series = "\n".join(f"| {s['lower_mounts']} | {s['ndof']} | {s['method']} | "
                       f"{1e3 * s['seconds_per_frequency']:.3g} ms | {s['peak_mb']:.0f} MB |"
                       for s in scaling)
    dofs = np.array([s["ndof"] for s in scaling], dtype=float)
    times = np.array([s["seconds_per_frequency"] for s in scaling])
    slope = np.polyfit(np.log(dofs[-4:]), np.log(times[-4:]), 1)[0]
    text = f"""# Performance

Measured by `python benchmarks/run.py` (about ten minutes on the 2-core
development machine), which rewrites this page. Every vibiso timing stands
next to the straightforward baseline measured in the same run
(`benchmarks/baseline.py`: the full dynamic stiffness and a dense solve at each
frequency); the ratio is baseline time over vibiso time.

Machine: {_machine()}.

| case | DOF | vibiso path | vibiso | baseline | ratio | peak memory | max. difference |
|---|---|---|---|---|---|---|---|
{chr(10).join(rows)}

- P1: the paper's two-stage example, loss factor 0.1 on every spring; 10,000
  log-spaced frequencies from 1 Hz to 1 kHz, one input, the forces in every
  grounded isolator. Target: at least 100x the baseline.
- P2: 4 machines of 5 t on 8 two-stage mounts each, a 20 t raft on 24 mounts,
  every spring with a frequency table; 10,000 frequencies. Target: 20x.
- P3: 10 machines on 10 two-stage mounts each, a raft on 1,000 two-stage
  mounts. Targets: the lowest 60 modes in 3 s; 2,000 frequencies with tables,
  summed vertical ground force, in 10 s within 2 GB.
- "max. difference" is the largest difference from the baseline over the
  frequencies the baseline was run at, relative to its largest value.

## Scaling

P3-like rafts (10 machines on 10 two-stage mounts each) on 10 to 10,000
two-stage lower mounts, 20 frequencies each:

| lower mounts | DOF | path | time per frequency | peak memory |
|---|---|---|---|---|
{series}

The time per frequency grows with the number of DOF with a log-log slope of
{slope:.2f} over the four largest models (1 is linear): the intermediate
masses are eliminated a 6x6 block at a time.

![time and memory against DOF](performance.png)
"""
    (DOCS / "performance.md").write_text(text)
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.5, 3.2), layout="constrained")
    left, right = fig.subplots(1, 2)
    left.loglog(dofs, times * 1e3, "o-")
    left.set(xlabel="DOF", ylabel="time per frequency (ms)", title="time")
    right.loglog(dofs, [s["peak_mb"] for s in scaling], "s-", color="C1")
    right.set(xlabel="DOF", ylabel="peak memory (MB)", title="memory")
    fig.savefig(DOCS / "performance.png", dpi=120)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--case", help=argparse.SUPPRESS)
    parser.add_argument("--scaling", type=int, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.case:
        print(json.dumps(run_case(*CASES[args.case])))
        return
    if args.scaling:
        print(json.dumps(run_scaling(args.scaling)))
        return
    cases = {}
    for name in CASES:
        cases[name] = _in_process(["--case", name])
        print(name, cases[name], flush=True)
    scaling = []
    for mounts in SCALING:
        scaling.append(_in_process(["--scaling", str(mounts)]))
        print(mounts, scaling[-1], flush=True)
    write_report(cases, scaling)


if __name__ == "__main__":
    main()
