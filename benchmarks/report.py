"""docs/performance.md from the records of `benchmarks/run.py`."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import numpy as np

#: What issue 8 found behind each target that the engine before its rewrite misses.
# Why a target is missed, as profiled after the engine rework (issue 8); shown only for
# a missed row, so a row that comes to be met drops its text by itself.
CAUSES = {
    "chain static": "profiled: the factorisation is a few ms; the rest is per-isolator work "
                    "that does not depend on the solver (assembling 5,000 elements, the "
                    "rigid-body check, one IsolatorLoads with its flags per isolator)",
    "chain frf": "profiled: assembling the 5,000 elements and measuring the fill (one sparse "
                 "LU of K) are paid once per call; with a plan held they are not",
    "P1 floor": "profiled: the modal product runs on the interleaved complex output map, "
                "about twice the floor's arithmetic; the floor's layout would change the "
                "bits of chunked sweeps, which tests compare exactly",
    "P1 dense": "follows from the floor ratio: the dense solve is the same, vibiso is slower "
                "than the floor",
    "P2": "each analysis observes every DOF and every isolator's deflection and forms the "
          "element forces from them, several times frf's outputs; ratios near 1.5x move "
          "with the machine's load from run to run",
    "P2 base_motion_response": "its loads depend on frequency (nfreq, ndof, ninputs), built "
                               "from each grounded isolator's ground map, and the ground's "
                               "part is added to every grounded deflection; ratios move with "
                               "the machine's load",
    "P2 foundation_response": "the primal coupling first forms the foundation's stiffness "
                              "through the 24 grounded mounts, -L^T Z_e G R_f (I + S R_f)^-1 "
                              "G^T Z_e L, a 72 x 72 complex solve per frequency, then the "
                              "one solve",
    "P3": "the condensed path's elimination of the 1,000 intermediate masses per frequency "
          "dominates; ratios move with the machine's load",
    "large static": "a sparse LU of the stiffness and the sparse rigid-body check; the "
                    "machine's load moves the time",
    "large frf": "the sparse LU per frequency",
    "large modes": "the shift-invert eigen-solution of the sparse matrices",
    "exudyn": "profiled: the TOML parse (0.3-0.7 ms, which Exudyn's side does not pay: it "
              "starts from parsed values), building and validating the model (about 0.7 ms) "
              "and the rigid-body check (0.2 ms)",
    "startup": "",
}


def _duration(seconds: float) -> str:
    minutes = round(seconds / 60)
    return f"{minutes} minute{'s' if minutes != 1 else ''}" if minutes else f"{seconds:.0f} s"


def _fmt(seconds: float) -> str:
    if seconds >= 1:
        return f"{seconds:.3g} s"
    return f"{seconds * 1e3:.3g} ms"


def _find(records: list[dict], case: str) -> dict | None:
    found = [r for r in records if r.get("case") == case]
    return found[-1] if found else None


def _bounded(records: list[dict], worker: str) -> dict | None:
    return next((r for r in records if r.get("case") == worker and "timed_out" in r), None)


def _verdict(met: bool, cause: str, detail: str = "") -> str:
    if met:
        return "met"
    why = "; ".join(part for part in (detail, cause) if part)
    return f"**missed**: {why}" if why else "**missed**"


def target_rows(records: list[dict]) -> list[str]:
    rows = []

    def row(case, target, measured, verdict):
        rows.append(f"| {case} | {target} | {measured} | {verdict} |")

    p1 = _find(records, "P1")
    if p1:
        ratio = p1["seconds"] / p1["floor_seconds"]
        row("P1 against the numpy floor", "<= 1.5x the floor",
            f"vibiso {_fmt(p1['seconds'])} ({p1['method']}), floor {_fmt(p1['floor_seconds'])}: "
            f"{ratio:.2f}x", _verdict(ratio <= 1.5, CAUSES["P1 floor"]))
        speedup = p1["baseline_seconds"] / p1.get("seconds_near_baseline", p1["seconds"])
        note = "" if p1["baseline_frequencies"] == p1["frequencies"] else \
            f", timed on {p1['baseline_frequencies']} frequencies and scaled"
        row("P1 against the dense per-frequency solve", ">= 100x",
            f"dense {_fmt(p1['baseline_seconds'])}{note}: {speedup:.0f}x",
            _verdict(speedup >= 100, CAUSES["P1 dense"]))
    frf = _find(records, "P2 frf")
    for name in ("load_response", "unbalance_response", "order_response",
                 "base_motion_response", "random_response", "foundation_response"):
        r = _find(records, f"P2 {name}")
        if r and frf:
            near = r.get("frf_seconds", frf["seconds"])  # frf timed next to it, if it was
            ratio = r["seconds"] / near
            method = f", method {r['method']}" if r.get("method", "-") != "-" else ""
            row(f"P2 `{name}`", "<= 1.5x `frf`",
                f"{_fmt(r['seconds'])}{method}; frf {_fmt(near)}: {ratio:.2f}x",
                _verdict(ratio <= 1.5, CAUSES.get(f"P2 {name}", CAUSES["P2"])))
    for how, label in (("summary", "`transmitted_summary`"),
                       ("forces", "`transmitted_forces(...).summed_magnitude`")):
        r = _find(records, f"P3 {how}")
        if r:
            row(f"P3 time, {label}", "<= 3 s", f"{_fmt(r['seconds'])} ({r['method']})",
                _verdict(r["seconds"] <= 3, CAUSES["P3"]))
            row(f"P3 memory, {label}", "<= 1 GB",
                f"{r['peak_mb']:.0f} MB peak (whole process; the model alone "
                f"{r['model_peak_mb']:.0f} MB)", _verdict(r["peak_mb"] <= 1024, ""))
        elif _bounded(records, f"p3_{how}"):
            bound = _bounded(records, f"p3_{how}")["timed_out"]
            row(f"P3 time, {label}", "<= 3 s", f"> {bound:.0f} s",
                _verdict(False, CAUSES["P3"], "stopped at the time bound"))
    build = _find(records, "large build")
    for step, target, limit in (("static", "<= 5 s", 5.0), ("frf", "<= 0.2 s per frequency", 0.2),
                                ("modes", "lowest 30 in <= 10 s", 10.0)):
        r = _find(records, f"large {step}")
        bound = _bounded(records, f"large_{step}")
        case = f"1,000 bodies on 10^5 isolators: {step}"
        if r and not (step == "frf" and bound and "second_call_per_frequency" not in r):
            measured = _fmt(r["seconds"])
            value = r["seconds"]
            if step == "frf":
                measured = f"{measured} for one frequency ({r['method']})"
                if "second_call_per_frequency" in r:
                    # the target is per frequency: the first call also assembles once
                    value = r["second_call_per_frequency"]
                    measured += (f", then {_fmt(value)} per frequency "
                                 "for two")
            if step == "modes" and r.get("method", "-") != "-":
                measured += f" ({r['method']})"
            if "peak_mb" in r:
                measured += f"; peak memory {r['peak_mb']:.0f} MB"
            row(case, target, measured, _verdict(value <= limit, CAUSES[f"large {step}"]))
        elif r and step == "frf":
            row(case, target, f"{_fmt(r['seconds'])} for one frequency ({r['method']}); the "
                f"second call stopped at {bound['timed_out']:.0f} s",
                _verdict(r["seconds"] <= limit, CAUSES["large frf"]))
        elif bound:
            row(case, target, f"> {bound['timed_out']:.0f} s (stopped at the time bound)",
                _verdict(False, CAUSES[f"large {step}"]))
        elif not build:
            row(case, target, "not run (the model was not built)", "-")
    chain = _find(records, "chain")
    if chain:  # issue 17 item 3: the cost-based method choice on a banded model
        what = (f"chain of {chain['ndof'] // 6} bodies on {chain['isolators']:,} isolators "
                f"({chain['ndof']:,} DOF)")
        ratio = chain["static_seconds"] / chain["static_lu_seconds"]
        row(f"{what}: static", "<= 20x a sparse LU of K",
            f"{_fmt(chain['static_seconds'])} ({chain['static_method']}); sparse LU "
            f"{_fmt(chain['static_lu_seconds'])}: {ratio:.0f}x",
            _verdict(ratio <= 20, CAUSES["chain static"]))
        ratio = chain["frf_seconds"] / chain["frf_lu_seconds"]
        row(f"{what}: frf at {chain['frf_frequencies']} frequencies",
            "<= 5x a sparse LU of Z(w) per frequency",
            f"{_fmt(chain['frf_seconds'])} ({chain['frf_method']}); sparse LUs "
            f"{_fmt(chain['frf_lu_seconds'])}: {ratio:.1f}x",
            _verdict(ratio <= 5, CAUSES["chain frf"]))
    for name in ("single_stage", "two_stage", "rafted"):
        r = _find(records, f"exudyn {name}")
        if not r:
            continue
        if "exudyn_seconds" not in r:
            row(f"`load` + `modes()`, paper {name.replace('_', '-')}", "faster than Exudyn",
                "Exudyn not available", "-")
            continue
        ratio = r["exudyn_seconds"] / r["seconds"]
        agree = f"frequencies agree to {r['agreement']:.1e}"
        if "coincident_agreement" in r:
            agree = (f"frequencies differ by {r['agreement']:.1e} (points differ: the "
                     f"elements differ, see below); with coincident points they agree to "
                     f"{r['coincident_agreement']:.1e}")
        row(f"`load` + `modes()`, paper {name.replace('_', '-')} ({r['ndof']} DOF)",
            "faster than Exudyn's build + eigen-solution",
            f"vibiso {_fmt(r['seconds'])}, Exudyn {r['exudyn']} {_fmt(r['exudyn_seconds'])}: "
            f"Exudyn/vibiso {ratio:.2f}; {agree}", _verdict(ratio > 1, CAUSES["exudyn"]))
    start = _find(records, "startup")
    if start:
        limit = start["bare_seconds"] + 0.150
        row("`vibiso modes examples/paper_two_stage.toml` start-up",
            '<= `python -c "import numpy, scipy.linalg"` + 150 ms',
            f"{_fmt(start['seconds'])} (median of {start['runs']}); bare import "
            f"{_fmt(start['bare_seconds'])}, so the limit is {_fmt(limit)}"
            + (f"; CPU time {_fmt(start['cpu_seconds'])} against "
               f"{_fmt(start['bare_cpu_seconds'])}" if "cpu_seconds" in start else ""),
            _verdict(start["seconds"] <= limit, _startup_cause(start)))
    for case in ("study optimise", "study optimise (differences)"):
        study = _find(records, case)
        if study:  # issue 10: a design study's cost per evaluation (benchmarks/study.py)
            from study import row as study_row
            rows.append(study_row(study))
    import report_scale  # the report at scale (issue 13)
    for case, target, measured, met in report_scale.target_rows(records):
        row(case, target, measured, _verdict(met, ""))
    return rows


def _design_section(records: list[dict]) -> str:
    """The page's section for the design tools and shock (issues 10 and 11): sensitivities
    against one evaluation, the shock runs against a sweep of the same size, the SRS and
    the response-spectrum check."""
    import shock

    parts = []
    sens = [r for r in records if str(r.get("case", "")).startswith("sensitivity ")]
    if sens:
        base = next((r["ms"] for r in sens if r["case"] == "sensitivity load + modes"), None)
        lines = [f"| {r['case'].removeprefix('sensitivity ')} | {r['ms']:.1f} ms | "
                 + (f"{r['ms'] / base:.2f} |" if base else "- |") for r in sens]
        parts.append("Analytic sensitivities (`benchmarks/sensitivity.py`): the two-stage "
                     f"example ({sens[0]['ndof']} DOF) with {sens[0]['parameters']} parameters, "
                     "medians; the ratio is to one `load` + `modes()`.\n\n"
                     "| call | time | ratio |\n|---|---|---|\n" + "\n".join(lines))
    shock_rows = shock.rows(records)
    if len(shock_rows) > 2:
        parts.append("Transient shock (`benchmarks/shock.py`): a 2,000-step pulse against a "
                     "2,000-frequency harmonic sweep of the same model, in the same run.\n\n"
                     + "\n".join(shock_rows))
    spectra = [r for r in records if str(r.get("case", "")).startswith(("SRS ", "design check"))]
    if spectra:
        parts.append("Shock response spectra and the design check (`benchmarks/srs.py`).\n\n"
                     "| case | time |\n|---|---|\n"
                     + "\n".join(f"| {r['case']} | {_fmt(r['seconds'])} |" for r in spectra))
    if not parts:
        return ""
    return "\n## Design tools and shock (issues 10, 11)\n\n" + "\n\n".join(parts) + "\n"


def _startup_cause(start: dict) -> str:
    """The largest imports vibiso adds to a bare numpy + scipy.linalg import."""
    extra = [(name, ms, parent) for name, ms, parent in
             start.get("importtime", {}).get("from_vibiso_ms", [])
             if name.split(".")[0] != "numpy" and name != "scipy.linalg"]
    seen, parts = set(), []
    for name, ms, parent in extra:
        root = name.split(".")[0] if name.split(".")[0] != "scipy" else name
        if root not in seen:
            seen.add(root)
            parts.append(f"`{name}` from `{parent}` {ms:.0f} ms")
    own = dict(start.get("importtime", {}).get("package_self_ms", [])).get("vibiso")
    if own:
        parts.insert(0, f"vibiso's own modules {own:.0f} ms (self time)")
    return ("imports beyond numpy and scipy.linalg: " + ", ".join(parts[:5])) if parts else ""


def _watched(prof: dict) -> str:
    watched = prof.get("watched")
    if not watched:
        return ""
    yes = [f"`{n}`" for n, seen in watched.items() if seen]
    no = [f"`{n}`" for n, seen in watched.items() if not seen]
    return (f"Of the heavy optional packages, {', '.join(yes) or 'none'} "
            f"{'is' if len(yes) == 1 else 'are'} imported at start-up; "
            f"{', '.join(no) or 'none'} {'is' if len(no) == 1 else 'are'} not.\n\n")


def _import_section(records: list[dict]) -> str:
    start = _find(records, "startup")
    if not start or "importtime" not in start:
        return ""
    prof = start["importtime"]
    direct = "\n".join(f"| `{name}` | `{parent}` | {ms:.0f} ms |"
                       for name, ms, parent in prof["from_vibiso_ms"][:10])
    entered = "\n".join(f"| {name} | {ms:.0f} ms | {', '.join(f'`{p}`' for p in parents)} |"
                        for name, ms, parents in prof["entered_ms"][:10])
    own = "\n".join(f"| {name} | {ms:.0f} ms |" for name, ms in prof["package_self_ms"][:8])
    return f"""
## What `vibiso modes` imports at start-up

`python -X importtime -m vibiso modes examples/paper_two_stage.toml`, one run
({prof['total_ms']:.0f} ms of imports in all; the absolute figures vary from
run to run on the shared machine). The largest imports made by vibiso's own modules
(cumulative, with what they import in turn):

| import | imported by | cumulative |
|---|---|---|
{direct}

Per package, where another package first enters it (cumulative):

| package | cumulative | entered from |
|---|---|---|
{entered}

{_watched(prof)}Own time of each package's modules (self, summed):

| package | self |
|---|---|
{own}
"""


def _load_note(records: list[dict]) -> str:
    loads = [r["load"] for r in records if "load" in r]
    if not loads:
        return ""
    text = (f" The machine is shared: its 1-minute load average was {min(loads):.1f} to "
            f"{max(loads):.1f} during the run ({os.cpu_count()} cores)")
    if max(loads) > (os.cpu_count() or 1):
        return text + (", so absolute times can be several times those of an idle machine; "
                       "the ratios are of times taken side by side.")
    return text + "."


def source_commit() -> str:
    try:
        import vibiso
        src = Path(vibiso.__file__).resolve().parent
        out = subprocess.run(["git", "-C", str(src), "log", "-1", "--format=%h", "--", "."],
                             capture_output=True, text=True, check=True)
        return out.stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def old_rows(records: list[dict]) -> list[str]:
    rows = []
    for case in ("P1", "P2 forces", "P3 modes", "P3 forces"):
        r = _find(records, case)
        if not r:
            continue
        base = r.get("baseline_seconds")
        ratio = f"{base / r['seconds']:.0f}x" if base else "-"
        note = ""
        if base and r["baseline_frequencies"] != r.get("frequencies"):
            count = r["baseline_frequencies"]
            note = f" (timed on {count} frequenc{'y' if count == 1 else 'ies'}, scaled)"
        diff = f"{r['max_relative_difference']:.1e}" if "max_relative_difference" in r else "-"
        name = {"P2 forces": "P2", "P3 forces": "P3"}.get(case, case)
        rows.append(f"| {name} | {r['ndof']} | {r['method']} | {_fmt(r['seconds'])} | "
                    f"{_fmt(base) if base else '-'}{note} | {ratio} | {r['peak_mb']:.0f} MB "
                    f"| {diff} |")
    return rows


def write(records: list[dict], machine: str, total: float, quick: bool, docs: Path,
          commit: str | None = None) -> None:
    """Rewrite ``docs/performance.md`` (and the scaling figure) from the run's records."""
    commit = commit or source_commit()
    targets = "\n".join(target_rows(records))
    old = "\n".join(old_rows(records))
    scaling = [r for r in records if str(r.get("case", "")).startswith("scaling ")
               and "seconds_per_frequency" in r]
    build = _find(records, "large build")
    build_note = (f"\n  Building it (10^5 `vibiso.Isolator` and one `System`) takes "
                  f"{_fmt(build['seconds'])}." if build else "")
    text = f"""# Performance

Measured by `python benchmarks/run.py` ({_duration(total)} on the 2-core
development machine{', the `--quick` subset' if quick else ''}), which rewrites
this page. Every ratio is of two things measured in the same run. Each case runs
in its own process (its peak memory is its own), and a step that runs past its
time bound is stopped and reported as "> bound".

Machine: {machine}; vibiso source at commit {commit}.{_load_note(records)}

## Targets (issue 8)

| case | target | measured | verdict |
|---|---|---|---|
{targets}

Accuracy of the fast paths: every path agrees with the dense direct solve to
1e-9 (tests/analysis/test_every_analysis.py). The modal paths' error grows as
eps (f / f1)^2 with frequency (about 1e-5 relative at 1 MHz on the two-stage
example), so `method="auto"` leaves them when that estimate passes 1e-10
(`MODAL_ACCURACY` in `vibiso/engine/solvers.py`; above about 2.3 kHz on the
two-stage example) and solves condensed or direct instead.

- The floor (`benchmarks/floor.py`): P1's eigenbasis and output map cached;
  per call one in-place complex weight array of modes x frequencies and one
  real matrix product on its float view. Both are timed warm (median of 7,
  interleaved) on 10,000 log-spaced frequencies from 1 Hz to 1 kHz, the forces
  in every grounded isolator for `machine.Fz`; they agree to rounding.
- The dense solve (`benchmarks/baseline.py`): at each frequency the full
  dynamic stiffness assembled from the isolators' public fields, a dense
  solve, and each grounded isolator's force.
- P2 (222 DOF, every spring with a frequency table), 200 frequencies from 1 Hz
  to 1 kHz, one load at `M1`: `frf` to every DOF from `M1.Fz` (the reference),
  a point load, an unbalance on `M1`, engine order 1, a vertical base
  acceleration, white-noise random vibration and the foundation on springs
  under the 24 grounded mounts. A call under 1 s is the median of three;
  `frf` is timed (median of three or more) right next to each analysis and
  each ratio is to that time.
- P3 (6,666 DOF: 10 machines on two-stage mounts on a raft on 1,000 two-stage
  mounts, frequency tables), 2,000 frequencies, the summed |Fz| over the
  grounded isolators for `M1.Fz`. Peak memory is the process's ru_maxrss.
- The large model (`models.large_grid`): 1,000 blocks of 2 t on a 40 x 25
  grid, each joined to its neighbours by 20 isolators per shared edge and to
  the ground by about 61 (10^5 isolators, no two-stage mounts, loss factor
  0.05): `static()`, `frf` from `B0_0.Fz` to `B0_0.z` at one frequency (then
  at two, per frequency), and `modes(n=30)`, each in its own process from the
  pickled model, each with a time bound.{build_note}
- Exudyn (`benchmarks/exudyn_models.py`, `pip install ".[bench]"`): rigid
  bodies with the same masses, inertia tensors and CoGs, and one
  `RigidBodySpringDamper` per isolator with the same 6x6 stiffness in the same
  local axes between the same points; `ComputeODE2Eigenvalues`. vibiso's time
  includes reading the TOML file, Exudyn's starts from the parsed values.
  Medians of interleaved runs in one process. In the rafted example the
  upper isolators' two points differ (0.35 m); there the paper's formulation
  (point_a's motion minus point_b's, fixed axes) and Exudyn's connector (a
  joint frame turning with its first body) are different elements, so the
  frequencies differ, and the check is made on the same model with
  coincident points instead.
- Start-up: whole-process wall time (and the process's CPU time), the two
  commands alternated after one warm-up each; medians.
{_import_section(records)}"""
    if old:
        text += f"""
## Against the dense solve (issue 5)

| case | DOF | vibiso path | vibiso | baseline | ratio | peak memory | max. difference |
|---|---|---|---|---|---|---|---|
{old}

- P1 as above (issue 5 target: 100x the baseline); P2 on 10,000 frequencies
  (target 20x); P3 modes: the lowest 60 (target 3 s); P3 2,000 frequencies with
  `transmitted_forces` (issue 5 target 10 s within 2 GB).
- "max. difference" is the largest difference from the dense solve over the
  frequencies it was run at, relative to its largest value.
"""
    design = _design_section(records)
    if design:
        text += design
    if scaling:
        series = "\n".join(f"| {s['lower_mounts']} | {s['ndof']} | {s['method']} | "
                           f"{1e3 * s['seconds_per_frequency']:.3g} ms | {s['peak_mb']:.0f} MB |"
                           for s in scaling)
        dofs = np.array([s["ndof"] for s in scaling], dtype=float)
        times = np.array([s["seconds_per_frequency"] for s in scaling])
        slope = np.polyfit(np.log(dofs[-4:]), np.log(times[-4:]), 1)[0]
        text += f"""
## Scaling

P3-like rafts (10 machines on 10 two-stage mounts each) on
{scaling[0]['lower_mounts']} to {scaling[-1]['lower_mounts']} two-stage lower mounts,
20 frequencies each:

| lower mounts | DOF | path | time per frequency | peak memory |
|---|---|---|---|---|
{series}

The time per frequency grows with the number of DOF with a log-log slope of
{slope:.2f} over the four largest models (1 is linear).

![time and memory against DOF](performance.png)
"""
        from matplotlib.figure import Figure

        fig = Figure(figsize=(6.5, 3.2), layout="constrained")
        left, right = fig.subplots(1, 2)
        left.loglog(dofs, times * 1e3, "o-")
        left.set(xlabel="DOF", ylabel="time per frequency (ms)", title="time")
        right.loglog(dofs, [s["peak_mb"] for s in scaling], "s-", color="C1")
        right.set(xlabel="DOF", ylabel="peak memory (MB)", title="memory")
        fig.savefig(docs / "performance.png", dpi=120)
    (docs / "performance.md").write_text(text)
