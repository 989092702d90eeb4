"""Run a study: serially in this process, or as a parallel map on Dask (``distributed``).

- ``executor="serial"``: every chunk in this process (no Dask).
- ``executor="dask"`` (the default): ``client`` if given; else ``Client(scheduler)`` for an existing
  cluster (``tcp://HOST:PORT``); else a :class:`distributed.LocalCluster` with ``workers`` single-threaded
  worker processes (default: the machine's cores), closed at the end.

Work is cut into chunks of point indices; each task rebuilds its points from the study (so only the
study and an index array travel) and evaluates them with an evaluator cached per worker process (an
SOCP is built once per worker and re-solved for every point). Results are appended to the
:class:`~graspopt.design.store.ResultStore` as each chunk completes, so an interrupted study resumes where
it stopped: a re-run skips every recorded point. A failing point is recorded with its error.

The outputs of a point do not depend on the chunk it ran in, the process, or the order of completion,
so serial and Dask runs give the same table.
"""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from graspopt.design.evaluator import Batch, Evaluator
from graspopt.design.grid import chunks, n_points, point_values, to_si
from graspopt.design.store import ResultStore, Table, check_out_dir
from graspopt.design.study import Study
from graspopt.errors import InvalidInput, Unreachable

__all__ = ["StudyRun", "run_study", "evaluate_chunk", "ChunkResult"]

log = logging.getLogger(__name__)

ProgressFn = Callable[[int, int], None]

# evaluators built in this process, by study fingerprint (a worker builds each study's evaluator once)
_CACHE: dict[str, Evaluator] = {}


@dataclass
class ChunkResult:
    """What a task returns: its point indices, parameter values (file units), outputs, errors, seconds."""

    points: NDArray[np.int64]
    params: dict[str, NDArray[np.float64]]
    outputs: dict[str, NDArray[np.float64]]
    errors: list[str]
    seconds: float


@dataclass
class StudyRun:
    """The outcome of :func:`run_study`.

    ``n_points`` is the study's size, ``n_skipped`` the points found already done in ``out``,
    ``n_computed`` the points computed now, ``n_failed`` the failed points in the whole table;
    ``complete`` says whether every point is recorded. ``summary`` comes from the evaluator (it has
    ``best``); ``plots`` are the files written.
    """

    study: Study
    out: Path
    n_points: int
    n_skipped: int
    n_computed: int
    table: Table
    summary: dict[str, Any]
    executor: str
    seconds: float
    plots: list[Path] = field(default_factory=list)
    results: Path | None = None  # the results file or folder (store.path)

    @property
    def n_failed(self) -> int:
        return self.table.n_failed

    @property
    def complete(self) -> bool:
        return len(self.table) == self.n_points

    def to_dict(self) -> dict[str, Any]:
        return {
            "study": self.study.name,
            "kind": self.study.kind,
            **({"method": self.summary["method"]} if "method" in self.summary else {}),
            "n_points": self.n_points,
            "n_done": len(self.table),
            "n_skipped": self.n_skipped,
            "n_computed": self.n_computed,
            "n_failed": self.n_failed,
            "complete": self.complete,
            "best": self.summary.get("best"),
            "summary": {k: v for k, v in self.summary.items() if k != "best"},
            "failures": self.table.failures()[:20],
            "executor": self.executor,
            "seconds": self.seconds,
            "out": str(self.out),
            "results": str(self.results) if self.results else None,
            "plots": [str(p) for p in self.plots],
        }


def _evaluator(study: Study) -> Evaluator:
    fp = study.fingerprint()
    ev = _CACHE.get(fp)
    if ev is None:
        ev = study.evaluator()
        _CACHE[fp] = ev
    return ev


def _error_text(e: BaseException) -> str:
    return f"{type(e).__name__}: {e}".replace("\n", " ")[:500]


def _check_batch(b: Batch, n: int, outputs: tuple[str, ...]) -> None:
    if len(b.errors) != n or any(len(v) != n for v in b.values.values()):
        raise ValueError(f"evaluator returned a batch of the wrong length (expected {n})")
    missing = [k for k in outputs if k not in b.values]
    if missing:
        raise ValueError(f"evaluator did not return outputs {missing}")


def evaluate_chunk(study: Study, points: NDArray[np.int64]) -> ChunkResult:
    """Evaluate the points ``points`` of ``study`` (runs on a worker, or in this process)."""
    t0 = time.perf_counter()
    ev = _evaluator(study)
    keys = tuple(o.key for o in ev.outputs)
    values = point_values(study, points)
    n = len(points)
    try:
        b = ev.evaluate(to_si(study, values))
        _check_batch(b, n, keys)
        outputs = {k: np.asarray(b.values[k], dtype=float) for k in keys}
        errors = list(b.errors)
    except Exception as e:  # isolate the bad point(s): one at a time
        log.debug("chunk of %d points raised %s; evaluating point by point", n, _error_text(e))
        outputs = {k: np.full(n, np.nan) for k in keys}
        errors = [""] * n
        for j in range(n):
            one = {k: v[j : j + 1] for k, v in values.items()}
            try:
                b = ev.evaluate(to_si(study, one))
                _check_batch(b, 1, keys)
                for k in keys:
                    outputs[k][j] = float(b.values[k][0])
                errors[j] = b.errors[0]
            except Exception as e1:
                errors[j] = _error_text(e1)
    for j, err in enumerate(errors):
        if err:
            for k in keys:
                outputs[k][j] = np.nan
    return ChunkResult(np.asarray(points), values, outputs, errors, time.perf_counter() - t0)


def _chunk_size(study: Study, ev_cls: type[Evaluator], n_pending: int, n_workers: int) -> int:
    if study.run.chunk_size:
        return study.run.chunk_size
    size = ev_cls.default_chunk
    # at least ~4 tasks per worker so that the progress bar moves and workers balance
    return max(1, min(size, -(-n_pending // max(1, 4 * n_workers))))


def run_study(
    study: Study,
    out: str | Path,
    *,
    executor: str = "dask",
    client: Any = None,
    scheduler: str | None = None,
    workers: int | None = None,
    limit: int | None = None,
    retry_failed: bool = False,
    progress: ProgressFn | None = None,
    plots: bool = True,
    connect_timeout: float = 10.0,
    format: str = "parquet",
) -> StudyRun:
    """Run ``study``, writing results into ``out`` as points complete, and summarise it.

    ``limit`` computes at most that many new points (then stops, resumable); ``retry_failed``
    recomputes recorded failures; ``progress(done, todo)`` is called after each chunk (it may raise, e.g.
    ``KeyboardInterrupt``: what finished is kept); ``connect_timeout`` [s] bounds the wait for
    ``scheduler``; ``format`` of the results, ``"parquet"`` or ``"csv"`` (see :mod:`.store`). Returns a
    :class:`StudyRun`.
    """
    if executor not in ("serial", "dask"):
        raise InvalidInput(f"executor = {executor!r}: expected 'serial' or 'dask'", key="executor", value=executor)
    if workers is not None and workers < 1:
        raise InvalidInput(f"workers = {workers}: expected >= 1", key="workers", value=workers)
    t0 = time.perf_counter()
    from graspopt.design.evaluator import evaluator_class

    ev_cls = evaluator_class(study.kind)
    out = Path(out)
    total = n_points(study)
    check_out_dir(out, ev_cls.plot_files)
    store = ResultStore(
        out, study.fingerprint(), study.keys, [o.key for o in ev_cls.outputs], study_name=study.name, format=format
    )
    done = store.done(include_failed=not retry_failed)
    pending, n_skipped = _pending(total, done, limit)
    log.info("study %r: %d points, %d already done, %d to compute", study.name, total, n_skipped, len(pending))
    n_computed = 0
    used = executor
    try:
        if len(pending) == 0:
            pass
        elif executor == "serial":
            size = _chunk_size(study, ev_cls, len(pending), 1)
            for c in chunks(pending, size):
                r = evaluate_chunk(study, c)
                store.append(r.points, r.params, r.outputs, r.errors)
                n_computed += len(c)
                if progress:
                    progress(n_computed, len(pending))
        else:
            n_computed, used = _run_dask(
                study, ev_cls, pending, store, client, scheduler, workers, progress, connect_timeout
            )
    except BaseException:
        store.discard()  # a first run that failed before recording a point leaves no folder behind
        raise
    finally:
        store.close()
    table = store.load()
    ev = _evaluator(study)
    summary = ev.summarize(table, study) if len(table) else {"best": None}
    run = StudyRun(study, out, total, n_skipped, n_computed, table, summary, used, time.perf_counter() - t0)
    run.results = store.path
    if plots and len(table):
        try:
            run.plots = ev.plots(table, summary, study, out)
        except Exception as e:  # a plot must never lose a study's results
            log.warning("study %r: plots failed: %s", study.name, _error_text(e))
    run.seconds = time.perf_counter() - t0
    return run


def _pending(total: int, done: Any, limit: int | None) -> tuple[NDArray[np.int64], int]:
    """The point indices still to compute (at most ``limit``, lowest first) and how many of ``total`` are ``done``.

    Without recorded points a ``limit`` needs no bookkeeping of the whole study (a 10^8-point study with ``--limit``
    starts at once); otherwise one flag per point."""
    if not done:
        n = total if limit is None else min(total, max(0, int(limit)))
        return np.arange(n, dtype=np.int64), 0
    todo = np.ones(total, dtype=bool)
    todo[np.fromiter((i for i in done if 0 <= i < total), dtype=np.int64)] = False
    n_skipped = total - int(np.count_nonzero(todo))
    if limit is None:
        return np.flatnonzero(todo).astype(np.int64, copy=False), n_skipped
    want, parts, got = max(0, int(limit)), [], 0
    for start in range(0, total, 1 << 22):  # the first ``limit`` pending points, block by block
        if got >= want:
            break
        idx = np.flatnonzero(todo[start : start + (1 << 22)])[: want - got] + start
        parts.append(idx.astype(np.int64, copy=False))
        got += idx.size
    return (np.concatenate(parts) if parts else np.zeros(0, dtype=np.int64)), n_skipped


def _run_dask(
    study: Study,
    ev_cls: type[Evaluator],
    pending: NDArray[np.int64],
    store: ResultStore,
    client: Any,
    scheduler: str | None,
    workers: int | None,
    progress: ProgressFn | None,
    connect_timeout: float = 10.0,
) -> tuple[int, str]:
    try:
        from distributed import Client, LocalCluster, as_completed
    except ImportError as e:  # pragma: no cover - distributed is in the cluster extra
        raise InvalidInput(
            "Dask execution needs distributed: pip install 'graspopt[cluster]' (or run serially)", key="scheduler"
        ) from e
    own_client = own_cluster = None
    try:
        if client is None:
            if scheduler:
                from graspopt.design.probe import probe_scheduler

                log.info("connecting to the Dask scheduler at %s", scheduler)
                probe_scheduler(scheduler, connect_timeout)  # silent or garbage servers: exit 1 within the timeout
                try:
                    own_client = client = Client(scheduler, timeout=f"{connect_timeout}s")
                except Exception as e:  # noqa: BLE001 - the environment, as an unreachable driver: exit 1
                    raise Unreachable(
                        f"--scheduler {scheduler}: cannot connect ({type(e).__name__}); "
                        "expected the address of a running scheduler, tcp://HOST:PORT"
                    ) from None
                label = f"dask {scheduler}"
            else:
                n = workers or os.cpu_count() or 1
                log.info("starting a LocalCluster with %d worker processes", n)
                own_cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None)
                own_client = client = Client(own_cluster)
                label = f"dask LocalCluster({n})"
        else:
            label = "dask client"
        n_workers = max(1, len(client.scheduler_info().get("workers", {})) or (workers or 1))
        size = _chunk_size(study, ev_cls, len(pending), n_workers)
        parts = chunks(pending, size)
        study_f = client.scatter(study, broadcast=True, hash=False)  # a fresh key per run
        futs = {client.submit(evaluate_chunk, study_f, c, pure=False): c for c in parts}
        n_computed = 0
        try:
            for fut in as_completed(list(futs)):
                try:
                    r = fut.result()
                except Exception as e:  # the task itself died (a lost worker, ...): not a point's failure
                    log.warning(
                        "a task of %d points was lost (%s); they stay pending for a re-run",
                        len(futs[fut]),
                        _error_text(e),
                    )
                    continue
                store.append(r.points, r.params, r.outputs, r.errors)
                n_computed += len(r.points)
                if progress:
                    progress(n_computed, len(pending))
        finally:
            client.cancel([f for f in futs if not f.done()])
        return n_computed, label
    finally:
        if own_client is not None:
            own_client.close()
        if own_cluster is not None:
            own_cluster.close()
