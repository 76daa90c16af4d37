"""Where a study's designs are evaluated: in this process, or on a Dask cluster.

The designs of a study are independent, so a study is a map of one function over
them. :class:`Runner` maps in-process by default (no extra dependency); with
``workers`` it starts a ``distributed.LocalCluster`` of that many worker processes,
and with ``scheduler`` it uses a running Dask cluster (``pip install
"vibiso[distributed]"``). The results come back in the order of the designs and do
not depend on where they ran. A task that raises is reported through ``on_error``
and the map goes on; a task whose worker is lost is retried (``retries``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from ..errors import AnalysisError, install_hint

__all__ = ["Runner", "RETRIES"]

#: How many times a task is resubmitted after its worker is lost.
RETRIES = 3


class Runner:
    """Maps a function over designs, in-process or on a Dask cluster.

    Use it as a context manager; the cluster it starts is closed on exit.

    Parameters
    ----------
    workers : int, optional
        Start a LocalCluster of this many worker processes on 127.0.0.1.
    scheduler : str, optional
        The address of a running Dask scheduler, ``tcp://HOST:PORT``.
    retries : int
        Resubmissions of a task whose worker is lost.

    Attributes
    ----------
    method : str
        ``"serial"``, ``"dask LocalCluster (N workers)"`` or ``"dask scheduler ADDRESS"``.
    """

    def __init__(self, *, workers: int | None = None, scheduler: str | None = None,
                 retries: int = RETRIES) -> None:
        if workers is not None and scheduler is not None:
            raise AnalysisError("give --workers (a local cluster) or --scheduler (a running "
                                "one), not both")
        if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int)
                                    or workers < 1):
            raise AnalysisError(f"workers must be a whole number >= 1, got {workers!r}")
        if scheduler is not None and (not isinstance(scheduler, str) or "://" not in scheduler):
            raise AnalysisError(f"scheduler must be an address such as tcp://127.0.0.1:8786, "
                                f"got {scheduler!r}")
        self.workers, self.scheduler, self.retries = workers, scheduler, retries
        self._client: Any = None
        self._cluster: Any = None
        if workers is not None:
            self.method = f"dask LocalCluster ({workers} workers)"
        elif scheduler is not None:
            self.method = f"dask scheduler {scheduler}"
        else:
            self.method = "serial"

    @property
    def client(self) -> Any:
        """The ``distributed.Client`` while the runner is open on a cluster, else None."""
        return self._client

    @property
    def scheduler_address(self) -> str | None:
        """The address of the cluster's scheduler while open, else None."""
        return None if self._client is None else self._client.scheduler.address

    def __enter__(self) -> Runner:
        if self.workers is None and self.scheduler is None:
            return self
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise AnalysisError("--workers and --scheduler need dask.distributed: "
                                f"{install_hint('distributed')}") from None
        if self.workers is not None:
            self._cluster = LocalCluster(n_workers=self.workers, threads_per_worker=1,
                                         processes=True, host="127.0.0.1",
                                         dashboard_address=None)
            self._client = Client(self._cluster)
        else:
            try:
                self._client = Client(self.scheduler, timeout="10s")
            except OSError as err:
                raise AnalysisError(f"cannot reach the Dask scheduler {self.scheduler}: "
                                    f"{err}") from None
        return self

    def __exit__(self, *exc: object) -> None:
        if self._client is not None:
            self._client.close()
        if self._cluster is not None:
            self._cluster.close()
        self._client = self._cluster = None

    def map(self, func: Callable[[Any], Any], items: Sequence[Any], *,
            on_error: Callable[[Any, str], Any],
            on_done: Callable[[int], None] | None = None) -> list[Any]:
        """``[func(item) for item in items]``, wherever this runner runs them.

        Parameters
        ----------
        func : callable
            Picklable (a module-level function or a ``functools.partial`` of one)
            when the runner is a Dask cluster.
        items : sequence
        on_error : callable
            ``on_error(item, message)`` gives the result of a task that raised.
        on_done : callable, optional
            Called with 1 as each task finishes (a progress bar's ``update``).

        Returns
        -------
        list
            In the order of ``items``.
        """
        done = on_done or (lambda n: None)
        out: list[Any]
        if self._client is None:
            out = []
            for item in items:
                try:
                    out.append(func(item))
                except Exception as err:  # a design's failure is a result; the study goes on
                    out.append(on_error(item, f"{type(err).__name__}: {err}"))
                done(1)
            return out
        from distributed import as_completed

        futures = self._client.map(func, list(items), retries=self.retries, pure=False)
        index = {f.key: n for n, f in enumerate(futures)}
        out = [None] * len(futures)
        for future in as_completed(futures):
            n = index[future.key]
            if future.status == "finished":
                out[n] = future.result()
            else:
                error = future.exception()
                out[n] = on_error(items[n], f"{type(error).__name__}: {error}")
            done(1)
        return out
