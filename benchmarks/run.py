"""vibiso's benchmarks: `python benchmarks/run.py` measures issue 8's targets and rewrites
docs/performance.md; `--quick` runs a subset in a few minutes and writes nothing unless
`--write` is given.

Every ratio is measured in the same run: vibiso against the hand-written numpy floor
(floor.py), the straightforward dense solve (baseline.py), its own `frf`, Exudyn and a
bare `import numpy, scipy.linalg`. Each case runs in its own process, so that its peak
memory (ru_maxrss) is its own and a step that runs too long is stopped at its time
bound (recorded as "> N s") instead of hanging the run. Only vibiso's public API and
`method=` arguments are used.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import vibiso

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
ROOT = HERE.parent
DOCS = ROOT / "docs"
EXAMPLES = ROOT / "examples"
PAPER = ("single_stage", "two_stage", "rafted")
SCALING = [10, 30, 100, 300, 1000, 3000]
#: Heavy optional packages whose presence at CLI start-up the import profile reports.
WATCHED_IMPORTS = ("pydantic", "tqdm", "plotly", "matplotlib", "jinja2", "pyuff", "pandas")
LARGE_PICKLE = Path(tempfile.gettempdir()) / f"vibiso-bench-large-{os.getpid()}.pickle"


def _peak_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def _emit(**record) -> None:
    """One JSON line to the parent, at once (a killed worker keeps what it printed)."""
    print(json.dumps(record), flush=True)


def _timed(call, repeat: int = 1):
    """``(median seconds, last result)`` of ``repeat`` calls."""
    times, result = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        result = call()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def _relative(a, b) -> float:
    return float(np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(np.asarray(b)).max())


# --------------------------------------------------------------------------- workers

def work_p1(quick: bool) -> None:
    """P1: vibiso's forces on the foundation against the floor and the dense solve."""
    import baseline
    import floor
    import models

    system = models.p1()
    load = "machine.Fz"
    freq = np.geomspace(1.0, 1000.0, 10_000)
    start = time.perf_counter()
    first = vibiso.transmitted_forces(system, freq, load)
    cold = time.perf_counter() - start
    start = time.perf_counter()
    floor_model = floor.P1Floor(system, load)
    floor_setup = time.perf_counter() - start
    vib, flo = [], []
    for _ in range(7):          # interleaved, so that drift hits both alike
        t, result = _timed(lambda: vibiso.transmitted_forces(system, freq, load))
        vib.append(t)
        t, values = _timed(lambda: floor_model(freq))
        flo.append(t)
    count = 1_000 if quick else 10_000
    t, reference = _timed(lambda: baseline.transmitted_forces(system, freq[:count], load))
    near = vib + [_timed(lambda: vibiso.transmitted_forces(system, freq,
                                                           load))[0] for _ in range(3)]
    _emit(case="P1", seconds_near_baseline=statistics.median(near), ndof=system.ndof,
          isolators=len(system.isolators), method=result.method,
          seconds=statistics.median(vib), cold_seconds=cold, floor_seconds=statistics.median(flo),
          floor_setup_seconds=floor_setup, baseline_seconds=t * len(freq) / count,
          baseline_frequencies=count, frequencies=len(freq),
          floor_difference=_relative(values, result.values),
          max_relative_difference=_relative(first.values[:count], reference), peak_mb=_peak_mb())


def _p2_analyses(system, freq):
    import vibiso

    cog = system.body("M1").cog
    point = vibiso.PointLoad("M1", cog, [0.0, 0.0, 1.0])
    grounded = [iso.name for iso in system.isolators if iso.grounded]
    foundation = vibiso.springs_foundation(grounded, [1e9, 1e9, 1e9], loss_factor=0.02)
    outputs = list(system.dof_labels)
    return {
        "frf": lambda: vibiso.frf(system, freq, inputs=["M1.Fz"], outputs=outputs),
        "transmitted_forces": lambda: vibiso.transmitted_forces(system, freq, "M1.Fz"),
        "load_response": lambda: vibiso.load_response(system, freq, point),
        "unbalance_response": lambda: vibiso.unbalance_response(
            system, freq * 60, vibiso.Unbalance("M1", cog, [1.0, 0.0, 0.0], 0.01)),
        "order_response": lambda: vibiso.order_response(
            system, freq * 60, vibiso.EngineOrder(1.0, "M1", force=[0.0, 0.0, 1e3])),
        "base_motion_response": lambda: vibiso.base_motion_response(
            system, freq, vibiso.BaseMotion(acceleration=[0, 0, 1, 0, 0, 0])),
        "random_response": lambda: vibiso.random_response(system, freq, 1.0, point),
        "foundation_response": lambda: vibiso.foundation_response(system, foundation, freq,
                                                                  "M1.Fz"),
    }


def work_p2(quick: bool) -> None:
    """P2: every frequency-domain analysis against frf on the same 200 frequencies."""
    import models

    system = models.p2()
    freq = np.geomspace(1.0, 1000.0, 200)
    calls = _p2_analyses(system, freq)
    frf = calls.pop("frf")
    frf()  # assembles and caches the matrices, not timed
    # frf is timed next to each analysis (three before, and after if it is fast), so that
    # each ratio holds when the shared machine's speed drifts
    times = [_timed(frf)[0] for _ in range(3)]
    _emit(case="P2 frf", seconds=statistics.median(times), method=frf().method,
          ndof=system.ndof)
    for name, call in calls.items():
        near = [_timed(frf)[0] for _ in range(3)]
        t, result = _timed(call)
        if t < 1.0:  # fast ones: the median of three, with frf between them
            runs = [t]
            for _ in range(2):
                near.append(_timed(frf)[0])
                runs.append(_timed(call)[0])
            t = statistics.median(runs)
        _emit(case="P2 " + name, seconds=t, method=result.method, ndof=system.ndof,
              frf_seconds=statistics.median(near))


def work_p2_forces(quick: bool) -> None:
    """The old P2 row: 10,000 frequencies of forces on the foundation, and the dense solve."""
    import baseline
    import models

    system = models.p2()
    freq = np.geomspace(1.0, 1000.0, 10_000)
    t, result = _timed(lambda: vibiso.transmitted_forces(system, freq, "M1.Fz"))
    peak = _peak_mb()
    count = 50 if quick else 200
    sample = np.geomspace(1.0, 1000.0, count)
    tb, reference = _timed(lambda: baseline.transmitted_forces(system, sample, "M1.Fz"))
    check = vibiso.transmitted_forces(system, sample, "M1.Fz").values
    _emit(case="P2 forces", ndof=system.ndof, method=result.method, seconds=t, peak_mb=peak,
          baseline_seconds=tb * len(freq) / count, baseline_frequencies=count,
          frequencies=len(freq), max_relative_difference=_relative(check, reference))


def work_p3_modes(quick: bool) -> None:
    import models

    system = models.p3()
    t, modes = _timed(lambda: vibiso.solve_modes(system, n=60))
    _emit(case="P3 modes", ndof=system.ndof, seconds=t, method=getattr(modes, "method", "-"),
          lowest_hz=float(modes.frequencies_hz[0]), peak_mb=_peak_mb())


def work_p3(quick: bool, how: str = "summary") -> None:
    """P3: 2,000 frequencies, summed vertical ground force; time and peak memory."""
    import baseline
    import models

    system = models.p3()
    freq = np.geomspace(1.0, 1000.0, 2_000)
    before = _peak_mb()
    if how == "summary":
        def call():
            summary = vibiso.transmitted_summary(system, freq, "M1.Fz")
            return summary.summed_magnitude[:, 2], summary.method
        t, (summed, method) = _timed(call)
    else:
        def call():
            forces = vibiso.transmitted_forces(system, freq, "M1.Fz")
            return forces.summed_magnitude("Fz"), forces.method
        t, (summed, method) = _timed(call)
    record = dict(case=f"P3 {how}", ndof=system.ndof, isolators=len(system.isolators),
                  seconds=t, method=method, peak_mb=_peak_mb(), model_peak_mb=before,
                  frequencies=len(freq))
    _emit(**record)
    if how == "forces" and not quick:  # the dense solve at one frequency, scaled
        start = time.perf_counter()
        reference = baseline.transmitted_forces(system, freq[:1], "M1.Fz")
        record["baseline_seconds"] = (time.perf_counter() - start) * len(freq)
        record["baseline_frequencies"] = 1
        record["max_relative_difference"] = _relative(
            np.abs(reference[..., 2]).sum(axis=1), summed[:1])
        _emit(**record)


def work_large(quick: bool, step: str) -> None:
    """1,000 bodies on 10^5 isolators: build (pickled for the other steps), static, frf, modes."""
    import pickle

    if step == "build":
        import models
        start = time.perf_counter()
        system = models.large_grid()
        built = time.perf_counter() - start
        LARGE_PICKLE.write_bytes(pickle.dumps(system, protocol=pickle.HIGHEST_PROTOCOL))
        _emit(case="large build", seconds=built, ndof=system.ndof,
              isolators=len(system.isolators), peak_mb=_peak_mb())
        return
    system = pickle.loads(LARGE_PICKLE.read_bytes())
    if step == "static":
        t, _ = _timed(lambda: vibiso.solve_static(system))
        _emit(case="large static", seconds=t, peak_mb=_peak_mb())
    elif step == "frf":
        f = [5.0, 12.0]
        plan = vibiso.Plan(system)  # the second call reuses what the first computed
        start = time.perf_counter()
        result = vibiso.frf(system, f[:1], inputs=["B0_0.Fz"], outputs=["B0_0.z"], plan=plan)
        first = time.perf_counter() - start
        _emit(case="large frf", seconds=first, frequencies=1, method=result.method,
              peak_mb=_peak_mb())
        start = time.perf_counter()
        result = vibiso.frf(system, f, inputs=["B0_0.Fz"], outputs=["B0_0.z"], plan=plan)
        _emit(case="large frf", seconds=first, frequencies=1, method=result.method,
              second_call_per_frequency=(time.perf_counter() - start) / len(f),
              peak_mb=_peak_mb())
    elif step == "modes":
        t, modes = _timed(lambda: vibiso.solve_modes(system, n=30))
        _emit(case="large modes", seconds=t, lowest_hz=float(modes.frequencies_hz[0]),
              method=getattr(modes, "method", "-"), peak_mb=_peak_mb())


def work_chain(quick: bool) -> None:
    """A chain of 250 bodies on 5,000 isolators (1,500 DOF, banded K): statics and a
    4-frequency frf by vibiso (a new plan each call: assembly and the method choice
    included) against a sparse LU of the same matrices, assembled beforehand."""
    import scipy.sparse.linalg

    import models
    from vibiso.engine.plan import SPLU_OPTIONS

    system = models.chain()
    freq = [2.0, 5.0, 11.0, 23.0]
    inputs, outputs = ["B0.Fz", "B125.Fx"], ["B0.z", "B125.x", "B249.ry"]
    repeat = 3 if quick else 7
    vibiso.solve_static(system)  # imports and first-call costs out of the timings
    static_s, (gravity,) = _timed(lambda: vibiso.solve_static(system), repeat)
    mats = vibiso.Plan(system).sparse  # the same matrices, assembled outside the timing
    rhs = np.asarray(mats.stiffness @ gravity.displacements)[:, None]  # gravity's loads
    options = SPLU_OPTIONS

    def static_lu():
        return scipy.sparse.linalg.splu(mats.stiffness.tocsc(), **options).solve(rhs)

    lu_s, solved = _timed(static_lu, repeat)
    frf_s, result = _timed(lambda: vibiso.frf(system, freq, inputs, outputs), repeat)
    rows = [system.dof_labels.index(label) for label in outputs]
    loads = np.zeros((system.ndof, len(inputs)), dtype=complex)
    for n, label in enumerate(inputs):
        body, load = label.split(".")
        loads[6 * system.body_index[body] + "Fx Fy Fz Mx My Mz".split().index(load), n] = 1.0

    def frf_lu():
        out = np.empty((len(freq), len(rows), len(inputs)), dtype=complex)
        for f, w in enumerate(2 * np.pi * np.asarray(freq)):
            lu = scipy.sparse.linalg.splu(mats.dynamic_stiffness(w), **options)
            out[f] = lu.solve(loads)[rows]
        return out

    lu_frf_s, reference = _timed(frf_lu, repeat)
    _emit(case="chain", ndof=system.ndof, isolators=len(system.isolators),
          static_seconds=static_s, static_method=gravity.method, static_lu_seconds=lu_s,
          static_agreement=_relative(gravity.displacements, solved[:, 0]),
          frf_seconds=frf_s, frf_method=result.method, frf_lu_seconds=lu_frf_s,
          frf_frequencies=len(freq), frf_agreement=_relative(result.values, reference),
          peak_mb=_peak_mb())


def work_exudyn(quick: bool) -> None:
    """`load` + `modes()` of the paper's examples against Exudyn's build + eigen-solution."""
    import exudyn_models
    import vibiso

    try:
        exudyn_models.version()
    except ImportError as err:
        for name in PAPER:
            _emit(case=f"exudyn {name}", error=f"Exudyn is not installed ({err})")
        return
    repeat = 11 if quick else 31
    for name in PAPER:
        path = EXAMPLES / f"paper_{name}.toml"
        system = vibiso.load(path)
        ours, theirs = [], []
        for _ in range(repeat):
            start = time.perf_counter()
            modes = vibiso.solve_modes(vibiso.load(path))
            ours.append(time.perf_counter() - start)
            start = time.perf_counter()
            frequencies = exudyn_models.eigenfrequencies_hz(system)
            theirs.append(time.perf_counter() - start)
        record = dict(case=f"exudyn {name}", seconds=statistics.median(ours),
                      exudyn_seconds=statistics.median(theirs), exudyn=exudyn_models.version(),
                      agreement=_relative(frequencies, modes.frequencies_hz),
                      ndof=system.ndof)
        if exudyn_models.differs(system):
            same = exudyn_models.coincident(system)
            record["coincident_agreement"] = _relative(exudyn_models.eigenfrequencies_hz(same),
                                                       vibiso.solve_modes(same).frequencies_hz)
        _emit(**record)


def work_scaling(quick: bool, lower_mounts: int) -> None:
    import models

    system = models.raft_system(10, 10, lower_mounts, 5000.0, 60000.0, two_stage_lower=True)
    freq = np.geomspace(1.0, 1000.0, 20)
    vibiso.transmitted_forces(system, freq[:1], "M1.Fz")  # plans and caches, not timed
    t, result = _timed(lambda: vibiso.transmitted_forces(system, freq, "M1.Fz"))
    _emit(case=f"scaling {lower_mounts}", ndof=system.ndof, lower_mounts=lower_mounts,
          method=result.method, seconds_per_frequency=t / len(freq), peak_mb=_peak_mb())


def work_sensitivity(quick: bool) -> None:
    import sensitivity  # benchmarks/sensitivity.py: analytic gradients against one evaluation

    for record in sensitivity.work(quick):
        _emit(**record)


WORKERS = {
    "p1": work_p1, "p2": work_p2, "p2_forces": work_p2_forces, "p3_modes": work_p3_modes,
    "p3_summary": lambda q: work_p3(q, "summary"), "p3_forces": lambda q: work_p3(q, "forces"),
    "large_build": lambda q: work_large(q, "build"),
    "large_static": lambda q: work_large(q, "static"),
    "large_frf": lambda q: work_large(q, "frf"), "large_modes": lambda q: work_large(q, "modes"),
    "exudyn": work_exudyn,
    "chain": work_chain,  # issue 17: the cost-based method choice on a banded model
    "study": lambda q: [_emit(**__import__("study").measure(q, g))
                        for g in ("auto", "differences")],
    "sensitivity": lambda q: work_sensitivity(q),
    "shock": lambda q: __import__("shock").work(q),  # benchmarks/shock.py: transient shock
    "srs": lambda q: __import__("srs").work(q),  # benchmarks/srs.py: shock spectra
}
import report_scale  # noqa: E402  (the report at scale, issue 13: its own module)

WORKERS.update(report_scale.WORKERS)


# --------------------------------------------------------------------------- the parent

def run_worker(name: str, timeout: float, quick: bool, *extra: str) -> list[dict]:
    """Run one worker in its own process; on its time bound, kill it and keep what it printed."""
    args = [sys.executable, __file__, "--worker", name, *extra] + (["--quick"] if quick else [])
    env = dict(os.environ, VIBISO_BENCH_PICKLE=str(LARGE_PICKLE))
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        start = time.perf_counter()
        proc = subprocess.Popen(args, stdout=out, stderr=err, text=True, env=env)
        try:
            proc.wait(timeout=timeout)
            timed_out = False
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
            timed_out = True
        elapsed = time.perf_counter() - start
        out.seek(0)
        err.seek(0)
        records = [json.loads(line) for line in out.read().splitlines()
                   if line.startswith("{")]
        error = err.read().strip().splitlines()
    if timed_out:
        records.append({"case": name, "timed_out": timeout, "elapsed": elapsed})
    elif proc.returncode:
        records.append({"case": name, "error": error[-1] if error else f"exit {proc.returncode}"})
    load = os.getloadavg()[0]
    for record in records:
        record.setdefault("load", load)
        print(json.dumps(record), flush=True)
    return records


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _median_wall(command: list[str], runs: int, env: dict,
                 cpu: list[float] | None = None) -> tuple[float, list[float]]:
    """Median wall time of ``runs`` whole runs of ``command``; each one's CPU time into ``cpu``."""
    times = []
    for _ in range(runs):
        before = _children_cpu()
        start = time.perf_counter()
        subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                       check=True, env=env, cwd=ROOT)
        times.append(time.perf_counter() - start)
        if cpu is not None:
            cpu.append(_children_cpu() - before)
    return statistics.median(times), times


def measure_startup(runs: int) -> dict:
    """Whole-process wall time of `vibiso modes` and of a bare numpy + scipy.linalg import,
    alternated run by run after one warm-up each; medians."""
    env = dict(os.environ)
    cli = [sys.executable, "-m", "vibiso", "modes", str(EXAMPLES / "paper_two_stage.toml")]
    bare = [sys.executable, "-c", "import numpy, scipy.linalg"]
    _median_wall(cli, 1, env)
    _median_wall(bare, 1, env)
    ours, theirs, our_cpu, their_cpu = [], [], [], []
    for _ in range(runs):
        ours += _median_wall(cli, 1, env, our_cpu)[1]
        theirs += _median_wall(bare, 1, env, their_cpu)[1]
    record = {"case": "startup", "seconds": statistics.median(ours),
              "bare_seconds": statistics.median(theirs), "runs": runs,
              "spread": [min(ours), max(ours)], "cpu_seconds": statistics.median(our_cpu),
              "bare_cpu_seconds": statistics.median(their_cpu)}
    record["importtime"] = import_profile(cli, env)
    record["load"] = os.getloadavg()[0]
    print(json.dumps(record), flush=True)
    return record


def import_profile(cli: list[str], env: dict, top: int = 12) -> dict:
    """`python -X importtime`: per package, the time of its imports where another package
    first enters it (cumulative, so with what it imports in turn; "from" names the
    importing module) and its modules' own time (self, summed)."""
    done = subprocess.run([cli[0], "-X", "importtime", *cli[1:]], capture_output=True,
                          text=True, env=env, cwd=ROOT)
    rows = []
    for line in done.stderr.splitlines():
        if not line.startswith("import time:") or "self [us]" in line:
            continue
        self_us, cumulative, name = line.split(":", 1)[1].split("|")
        depth = (len(name) - len(name.lstrip()) - 1) // 2
        rows.append((name.strip(), int(self_us), int(cumulative), depth))
    # importtime prints a module after what it imports, one level deeper: walk it backwards
    # to find each module's importer.
    entries: dict[str, list] = {}
    from_vibiso: list[tuple[str, float, str]] = []
    stack: list[tuple[int, str]] = []
    for name, _, cumulative, depth in reversed(rows):
        while stack and stack[-1][0] >= depth:
            stack.pop()
        parent = stack[-1][1] if stack else ""
        stack.append((depth, name))
        root = name.split(".")[0]
        if parent.split(".")[0] == "vibiso" and root != "vibiso":
            from_vibiso.append((name, cumulative / 1e3, parent))
        if root != parent.split(".")[0]:
            entry = entries.setdefault(root, [0, set()])
            entry[0] += cumulative
            entry[1].add(parent or "-")
    packages: dict[str, int] = {}
    for name, self_us, _, _ in rows:
        packages[name.split(".")[0]] = packages.get(name.split(".")[0], 0) + self_us
    ranked = sorted(entries.items(), key=lambda item: -item[1][0])
    imported = {name.split(".")[0] for name, _, _, _ in rows}
    return {"total_ms": sum(r[1] for r in rows) / 1e3,
            "watched": {name: name in imported for name in WATCHED_IMPORTS},
            "entered_ms": [(n, c / 1e3, sorted(p)[:3]) for n, (c, p) in ranked[:top]],
            "from_vibiso_ms": sorted(from_vibiso, key=lambda r: -r[1])[:top],
            "package_self_ms": sorted(((n, s / 1e3) for n, s in packages.items()),
                                      key=lambda r: -r[1])[:top]}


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
    blas = os.environ.get("OPENBLAS_CORETYPE")
    return (f"{cpu}, {os.cpu_count()} cores{f' (OPENBLAS_CORETYPE={blas})' if blas else ''}; "
            f"Python {platform.python_version()}, numpy {numpy.__version__}, "
            f"scipy {scipy.__version__}, vibiso {vibiso.__version__}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true",
                        help="a subset (P1, P2, P3, the large model's frf and modes with "
                             "short bounds, Exudyn, start-up); docs are not written")
    parser.add_argument("--write", action="store_true", help="with --quick, write the docs anyway")
    parser.add_argument("--no-write", action="store_true", help="never write the docs")
    parser.add_argument("--json", type=Path, help="also save every record to this file")
    parser.add_argument("--report-from", type=Path, metavar="JSON",
                        help="rewrite the docs from records saved with --json, running nothing")
    parser.add_argument("--case", choices=sorted(WORKERS), metavar="NAME",
                        help="run only this case (its own process and time bound) and print "
                             "its records; the docs are not written. One of: "
                             + ", ".join(sorted(WORKERS)))
    parser.add_argument("--worker", help=argparse.SUPPRESS)
    parser.add_argument("--scaling", type=int, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        if args.worker == "scaling":
            work_scaling(args.quick, args.scaling)
        else:
            WORKERS[args.worker](args.quick)
        return
    if args.case:
        run_worker(args.case, 600, args.quick)
        return
    if args.report_from:
        import report
        saved = json.loads(args.report_from.read_text())
        report.write(saved["records"], saved["machine"], saved["total"], saved["quick"], DOCS,
                     saved.get("commit"))
        return
    quick = args.quick
    started = time.perf_counter()
    records: list[dict] = []
    plan = [("p1", 120), ("p2", 240), ("p2_forces", 120), ("p3_modes", 60),
            ("p3_summary", 120), ("p3_forces", 120 if quick else 180), ("exudyn", 120),
            ("study", 300), ("sensitivity", 120), ("shock", 300), ("srs", 120),
            ("chain", 180)]
    if quick:
        plan = [p for p in plan if p[0] not in ("p2_forces", "p3_modes", "p3_forces")]
    else:
        plan += [(name, report_scale.BOUND) for name in report_scale.WORKERS]
    for name, bound in plan:
        records += run_worker(name, bound, quick)
    large_bound = 30 if quick else 60
    build = run_worker("large_build", 120, quick)
    records += build
    if LARGE_PICKLE.exists():
        steps = ["frf", "modes"] if quick else ["static", "frf", "modes"]
        for step in steps:
            records += run_worker(f"large_{step}", large_bound, quick)
        LARGE_PICKLE.unlink()
    records.append(measure_startup(5 if quick else 9))
    if not quick:
        for mounts in SCALING:
            records += run_worker("scaling", 120, quick, "--scaling", str(mounts))
    total = time.perf_counter() - started
    print(f"total {total:.0f} s", flush=True)
    if args.json:
        import report
        args.json.write_text(json.dumps({"records": records, "machine": _machine(),
                                         "total": total, "quick": quick,
                                         "commit": report.source_commit()}, indent=1))
    if (not quick or args.write) and not args.no_write:
        import report
        report.write(records, _machine(), total, quick, DOCS)


if __name__ == "__main__":
    if os.environ.get("VIBISO_BENCH_PICKLE"):
        LARGE_PICKLE = Path(os.environ["VIBISO_BENCH_PICKLE"])
    main()
