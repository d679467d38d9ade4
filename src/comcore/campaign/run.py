"""Running a campaign: chunks of scenes sent to an executor, each stored as soon as it is done.

Executors: ``serial`` (in this process), ``process`` (a standard-library process pool,
the default) and ``dask`` (``dask.distributed``: a running cluster at ``scheduler`` or
``$DASK_SCHEDULER_ADDRESS``, else a ``LocalCluster`` started and closed here). A chunk is
about a hundred to a thousand scenes, so each task is worth its scheduling overhead. A
pool whose worker dies is replaced and its unfinished chunks are sent again (at most
three times); Dask re-runs a task whose worker died (``retries``). The driver writes
every chunk file, so workers need no shared folder.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from comcore.campaign.evaluate import run_chunk
from comcore.campaign.made_by import PlannerMismatchError, describe, made_by
from comcore.campaign.spec import CampaignSpec
from comcore.campaign.store import ResultStore
from comcore.errors import ComcoreError, InputError, MissingExtraError
from comcore.planning.astar import THREADS_VARIABLE

__all__ = ["EXECUTORS", "RunSummary", "run_campaign"]

EXECUTORS = ("serial", "process", "dask")
_POOL_RESTARTS = 3


@dataclass
class RunSummary:
    chunks: int
    already_done: int
    ran: int
    rows: int
    seconds: float


def run_campaign(
    spec_doc: dict[str, Any],
    spec: CampaignSpec,
    out_dir: str | Path,
    *,
    executor: str = "process",
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = True,
) -> RunSummary:
    import time

    # The dask executor connects first: a scheduler that does not answer is said before anything is written.
    dask = _dask_client(workers, scheduler) if executor == "dask" else None
    bar = None
    try:
        planner = made_by()
        store = ResultStore(out_dir)
        store.open(spec_doc, planner)
        chunks = spec.chunks()
        todo = [c for c in chunks if not store.done(c[0], c[1])]
        t0 = time.perf_counter()
        bar, advance = _progress(progress, len(chunks), len(chunks) - len(todo), spec.name)

        def store_chunk(chunk: tuple[str, int, int], rows: list[dict[str, Any]]) -> None:
            store.write_chunk(chunk[0], chunk[1], rows)
            advance()

        if executor == "serial":
            for c in todo:
                store_chunk(c, run_chunk(spec_doc, *c))
        elif executor == "process":
            _run_pool(spec_doc, todo, workers, store_chunk, planner)
        elif executor == "dask":
            assert dask is not None
            _run_dask(spec_doc, todo, dask[0], store_chunk, planner)
        else:
            raise ValueError(f"executor must be one of {EXECUTORS}")
    finally:
        if bar is not None:
            bar.stop()
        if dask is not None:
            _close(*dask)
    rows = store.finalise(spec)
    return RunSummary(len(chunks), len(chunks) - len(todo), len(todo), rows, time.perf_counter() - t0)


def _progress(enabled: bool, total: int, done: int, name: str) -> tuple[Any, Callable[[], None]]:
    if not enabled:
        return None, lambda: None
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    bar = Progress(
        TextColumn(f"campaign {name}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("chunks"),
        TimeRemainingColumn(),
        console=Console(stderr=True),
        transient=True,
    )
    bar.start()
    task = bar.add_task("chunks", total=total, completed=done)
    return bar, lambda: bar.advance(task)


def worker_pool(workers: int | None):  # type: ignore[no-untyped-def]
    """The process executor's pool: one worker per processor (or ``workers``), phase 1 on one
    thread in each (:func:`one_thread_each`)."""
    from concurrent.futures import ProcessPoolExecutor

    return ProcessPoolExecutor(max_workers=workers or os.cpu_count() or 1, initializer=one_thread_each)


def one_thread_each() -> None:
    """In a worker of a campaign's pool: phase 1 on one thread (``COMCORE_THREADS=1``) unless the
    campaign's caller set the variable. The workers fill the processors already, one chunk each;
    a large scene's phase 1 on threads in each of them would only make them take turns
    (:func:`comcore.planning.astar.threads`)."""
    os.environ.setdefault(THREADS_VARIABLE, "1")


def _run_pool(
    spec_doc: dict[str, Any],
    todo: list[tuple[str, int, int]],
    workers: int | None,
    store_chunk: Callable[[tuple[str, int, int], list[dict[str, Any]]], None],
    planner: dict[str, str],
) -> None:
    from concurrent.futures import FIRST_COMPLETED, wait
    from concurrent.futures.process import BrokenProcessPool

    remaining = list(todo)
    for _attempt in range(_POOL_RESTARTS + 1):
        if not remaining:
            return
        pool = worker_pool(workers)
        futures = {pool.submit(run_chunk, spec_doc, *c, planner): c for c in remaining}
        broken = False
        try:
            pending = set(futures)
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for fut in done:
                    try:
                        rows = fut.result()
                    except BrokenProcessPool:
                        broken = True
                        continue  # its chunk stays in `remaining` and goes to the next pool
                    store_chunk(futures[fut], rows)
                    remaining.remove(futures[fut])
        except BaseException:
            pool.shutdown(wait=False, cancel_futures=True)
            raise
        pool.shutdown(wait=True, cancel_futures=True)
        if broken and remaining:
            print(
                f"comcore: a worker died; sending its {len(remaining)} unfinished chunk(s) to a new pool",
                file=sys.stderr,
            )
    if remaining:
        raise ComcoreError(f"workers kept dying: {len(remaining)} chunk(s) not done; run the campaign again")


#: How long the dask executor waits for a named scheduler to answer before saying it did not.
CONNECT_TIMEOUT_S = 30


def _dask_client(workers: int | None, scheduler: str | None):  # type: ignore[no-untyped-def]
    """``(client, cluster)``: a client of the scheduler at ``scheduler`` (or ``$DASK_SCHEDULER_ADDRESS``),
    ``cluster`` ``None``; else of a :func:`local_cluster` of ``workers`` started here."""
    try:
        from dask.distributed import Client
    except ImportError:
        raise MissingExtraError("the dask executor needs dask.distributed: pip install 'comcore[dask]'") from None
    address = scheduler or os.environ.get("DASK_SCHEDULER_ADDRESS")
    if not address:
        cluster = local_cluster(workers)
        return Client(cluster), cluster
    named_by = "--scheduler" if scheduler else "DASK_SCHEDULER_ADDRESS"
    try:
        return Client(address, timeout=f"{CONNECT_TIMEOUT_S}s"), None
    except ValueError as exc:  # (not an address dask reads)
        raise InputError(named_by, None, f"not a Dask scheduler address: {exc}") from None
    except OSError as exc:  # (nothing answered there in time)
        raise InputError(named_by, None, f"no Dask scheduler answered at {address}: {exc}") from None


def _close(client, cluster) -> None:  # type: ignore[no-untyped-def]
    client.close()
    if cluster is not None:
        cluster.close()


def _run_dask(
    spec_doc: dict[str, Any],
    todo: list[tuple[str, int, int]],
    client,  # type: ignore[no-untyped-def]
    store_chunk: Callable[[tuple[str, int, int], list[dict[str, Any]]], None],
    planner: dict[str, str],
) -> None:
    """Each chunk a task of ``client``'s cluster, its rows stored as it comes back (the caller closes both)."""
    from dask.distributed import as_completed

    futures = {}
    for c in todo:
        fut = client.submit(
            run_chunk, spec_doc, *c, planner, pure=False, retries=3, key=f"comcore-{c[0]}-{c[1]}-{os.getpid()}"
        )
        futures[fut] = c
    for fut in as_completed(list(futures)):
        try:
            rows = fut.result()
        except TypeError as exc:
            if "run_chunk()" not in str(exc):
                raise
            # (a worker whose comcore is older than the planner check: its run_chunk takes no planner)
            raise PlannerMismatchError(
                f"a worker runs an older comcore than the campaign's {describe(planner)} ({exc}): its rows "
                "would mix two planners; install the same comcore on every worker"
            ) from None
        store_chunk(futures[fut], rows)


def local_cluster(workers: int | None):  # type: ignore[no-untyped-def]
    """The dask executor's cluster when no scheduler is named: one worker process per processor
    (or ``workers``), one thread each, phase 1 on one thread in each (:func:`one_thread_each`)."""
    from dask.distributed import LocalCluster

    return LocalCluster(
        n_workers=workers or os.cpu_count() or 1,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        env={THREADS_VARIABLE: os.environ.get(THREADS_VARIABLE, "1")},
    )
