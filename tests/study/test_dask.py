"""Issue 10, "Done when: Dask": a study run serially and on a real LocalCluster (scheduler
and worker processes on 127.0.0.1, started here) gives identical results, a design that
fails is reported, and a running cluster is reached by its address."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import vibiso
from vibiso.study import Runner, optimise, read_study, run_sweep, run_tolerance

distributed = pytest.importorskip("distributed", reason='needs "vibiso[distributed]"')

ROOT = Path(__file__).resolve().parents[2]
MODEL = ROOT / "examples" / "studies" / "inclined_pairs.toml"


def _same(a, b):
    assert len(a) == len(b)
    for x, y in zip(a, b):
        assert x.error == y.error
        assert np.array_equal(x.frequencies_hz, y.frequencies_hz)
        assert x.purity == y.purity and x.constraints == y.constraints
        assert x.objective == y.objective or (np.isnan(x.objective) and np.isnan(y.objective))


@pytest.mark.slow
def test_serial_and_local_cluster_give_identical_results():
    model = vibiso.ParametrisedModel.read(MODEL)
    sweep = read_study({"sweep": {"beta": [0.0, 10.0, 13.644, 20.0], "k_p": [1e6, -1e6]},
                        "objective": {"decouple": ["machine.y", "machine.rx"]}})
    tolerance = read_study(ROOT / "examples" / "studies" / "tolerance.toml")
    multistart = read_study({"variables": {"beta": {"lower": 0.0, "upper": 30.0}},
                             "objective": {"decouple": ["machine.y", "machine.rx"]},
                             "optimise": {"starts": 3, "seed": 2}})
    catalogue = read_study(ROOT / "examples" / "studies" / "catalogue.toml")
    serial = (run_sweep(model, sweep), run_tolerance(model, tolerance), optimise(model, multistart),
              optimise(model, catalogue))
    done = []
    with Runner(workers=2) as runner:
        assert runner.method == "dask LocalCluster (2 workers)"
        workers = runner.client.scheduler_info()["workers"]
        assert len(workers) == 2 and all("127.0.0.1" in w for w in workers)
        cluster = (run_sweep(model, sweep, runner=runner, on_done=done.append),
                   run_tolerance(model, tolerance, runner=runner),
                   optimise(model, multistart, runner=runner),
                   optimise(model, catalogue, runner=runner))
        # a running cluster, reached by its scheduler's address
        with Runner(scheduler=runner.scheduler_address) as remote:
            again = run_sweep(model, sweep, runner=remote)
    assert len(done) == 8
    _same(serial[0].evaluations, cluster[0].evaluations)
    _same(serial[0].evaluations, again.evaluations)
    failed = [e for e in cluster[0].evaluations if not e.ok]
    assert len(failed) == 4 and all("stiffness" in e.error for e in failed)
    _same(serial[1].evaluations, cluster[1].evaluations)
    assert serial[2].parameters == cluster[2].parameters
    _same(serial[2].history, cluster[2].history)
    assert serial[3].parts == cluster[3].parts == {"mounts": "GM-040"}
    _same(serial[3].history, cluster[3].history)


def _dies_once(marker: str) -> str:
    """A task that kills its worker process the first time it runs (a lost worker)."""
    import os

    path = Path(marker)
    if not path.exists():
        path.write_text("died")
        os._exit(1)
    return "ran"


@pytest.mark.slow
def test_a_lost_workers_task_is_retried(tmp_path):
    import cloudpickle

    cloudpickle.register_pickle_by_value(__import__(__name__))
    with Runner(workers=1) as runner:
        out = runner.map(_dies_once, [str(tmp_path / "marker")],
                         on_error=lambda item, message: message)
    assert out == ["ran"]
    assert (tmp_path / "marker").read_text() == "died"


def test_runner_arguments_are_checked():
    with pytest.raises(vibiso.AnalysisError, match="not both"):
        Runner(workers=2, scheduler="tcp://127.0.0.1:8786")
    with pytest.raises(vibiso.AnalysisError, match="workers must be a whole number"):
        Runner(workers=0)
    with pytest.raises(vibiso.AnalysisError, match="scheduler must be an address"):
        Runner(scheduler="localhost")


@pytest.mark.slow
def test_cli_workers_give_the_serial_json(capsys):
    import json

    from vibiso.cli import main

    args = ["sweep", str(MODEL), "--study", str(ROOT / "examples" / "studies" / "sweep.toml"),
            "--json"]
    assert main(args) == 0
    serial = json.loads(capsys.readouterr().out)
    assert main([*args, "--workers", "2"]) == 0
    cluster = json.loads(capsys.readouterr().out)
    assert cluster["method"] == "dask LocalCluster (2 workers)"
    assert cluster["evaluations"] == serial["evaluations"]
