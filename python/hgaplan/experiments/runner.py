"""Run independent jobs on a local process pool or a Dask cluster.

A job is a call ``fn(**kwargs)`` of a module-level function (so that it pickles), returning
something picklable. The benchmark suite (``python -m hgaplan bench``) and the paper reproduction
(``python -m hgaplan reproduce``) hand their runs to a :class:`Runner`::

    from hgaplan.experiments import Runner

    with Runner(workers=2) as runner:                    # concurrent.futures process pool
        results = runner.map(my_job, [{"seed": s} for s in range(20)])

    with Runner(scheduler="tcp://10.0.0.5:8786") as runner:   # dask.distributed
        results = runner.map(my_job, jobs, progress=print_progress)

Results come back in the order of the jobs whatever order they finish in. A job that raises
re-raises in ``map`` (with the job's index in the message), after the other jobs finished or were
cancelled.
"""

from __future__ import annotations

import concurrent.futures
import os
from dataclasses import dataclass
from typing import Any, Callable, Optional, Sequence

ProgressFn = Callable[[int, int], None]
"""Called as ``progress(done, total)`` on the calling thread after each job finishes."""


@dataclass
class JobError(RuntimeError):
    """A job raised: which one and why."""

    index: int
    kwargs: dict
    message: str

    def __str__(self) -> str:
        return f"job {self.index} ({self.kwargs!r}) failed: {self.message}"


def default_workers() -> int:
    """Half the cores, at least one: the benchmarks measure time, and two timed jobs on two cores
    slow each other down (memory bandwidth, turbo, other users)."""
    return max(1, (os.cpu_count() or 1) // 2)


class Runner:
    """Executes jobs locally (a process pool, or inline with ``workers=0``) or on a Dask cluster.

    ``scheduler``: the address of a ``dask.distributed`` scheduler ("tcp://host:8786"), or a
    ``distributed.Client`` / ``LocalCluster`` object. Without it, ``workers`` processes run the jobs
    (``None``: :func:`default_workers`; ``0``: in this process, one after the other, which is what
    tests and debuggers want).

    Thread safety: one Runner per thread.
    """

    def __init__(self, scheduler: Any = None, workers: Optional[int] = None):
        if workers is not None and workers < 0:
            raise ValueError(f"workers must be >= 0, while {workers} was given")
        self.scheduler = scheduler
        self.workers = default_workers() if workers is None else workers
        self._client = None
        self._owns_client = False
        self._pool: Optional[concurrent.futures.Executor] = None

    @property
    def kind(self) -> str:
        """"dask", "processes" or "inline"."""
        if self.scheduler is not None:
            return "dask"
        return "processes" if self.workers > 0 else "inline"

    def describe(self) -> str:
        if self.kind == "dask":
            client = self._dask_client()
            n = len(client.scheduler_info().get("workers", {}))
            return f"Dask cluster at {client.scheduler.address} ({n} workers)"
        if self.kind == "processes":
            return f"local process pool ({self.workers} worker{'s' if self.workers != 1 else ''})"
        return "inline (this process)"

    def _dask_client(self):
        if self._client is None:
            try:
                from distributed import Client
            except ImportError as e:  # pragma: no cover - depends on the environment
                raise RuntimeError("--scheduler needs dask.distributed: pip install 'dask[distributed]'") from e
            if isinstance(self.scheduler, Client):
                self._client = self.scheduler
            elif isinstance(self.scheduler, str):
                self._client = Client(self.scheduler)
                self._owns_client = True
            else:  # a cluster object (LocalCluster, SSHCluster, ...)
                self._client = Client(self.scheduler)
                self._owns_client = True
        return self._client

    def map(self, fn: Callable[..., Any], jobs: Sequence[dict], progress: Optional[ProgressFn] = None) -> list:
        """Runs ``fn(**job)`` for every job; returns the results in job order."""
        jobs = list(jobs)
        total = len(jobs)
        results: list = [None] * total
        errors: list[JobError] = []
        done = 0

        def finished(index: int, value: Any = None, error: Optional[BaseException] = None) -> None:
            nonlocal done
            done += 1
            if error is not None:
                errors.append(JobError(index, jobs[index], f"{type(error).__name__}: {error}"))
            else:
                results[index] = value
            if progress is not None:
                progress(done, total)

        if total == 0:
            return results
        if self.kind == "inline":
            for i, job in enumerate(jobs):
                try:
                    finished(i, fn(**job))
                except Exception as e:  # noqa: BLE001 - reported with the job
                    finished(i, error=e)
        elif self.kind == "processes":
            if self._pool is None:
                self._pool = concurrent.futures.ProcessPoolExecutor(max_workers=self.workers)
            futures = {self._pool.submit(fn, **job): i for i, job in enumerate(jobs)}
            for future in concurrent.futures.as_completed(futures):
                error = future.exception()
                finished(futures[future], None if error else future.result(), error)
        else:
            from distributed import as_completed

            client = self._dask_client()
            # pure=False: two identical jobs are two runs (timings differ), not one cached result.
            futures = {client.submit(fn, pure=False, **job): i for i, job in enumerate(jobs)}
            for future in as_completed(list(futures)):
                index = futures[future]
                if future.status == "error":
                    finished(index, error=future.exception())
                else:
                    finished(index, future.result())
        if errors:
            errors.sort(key=lambda e: e.index)
            raise errors[0]
        return results

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True)
            self._pool = None
        if self._client is not None and self._owns_client:
            self._client.close()
        self._client = None

    def __enter__(self) -> "Runner":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
