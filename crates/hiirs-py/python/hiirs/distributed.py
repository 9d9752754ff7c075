"""hiirs beyond one machine, on a ``dask.distributed`` cluster.

:func:`simulate_many` spreads the nonlinear simulation of many designs over the workers of
a client: each task carries its designs and its road seeds, so the result is identical to
:func:`hiirs.simulate_designs` run serially on one machine. For pymoo, give
``hiirs.pymoo.DesignProblem(fidelity="nonlinear",
elementwise_runner=pymoo.parallelization.dask.DaskParallelization(client))``.

Every worker needs ``hiirs`` installed (the same version) and, when ``config`` is a path,
the file at that path; a dict config travels with the tasks.
"""

from __future__ import annotations

import re
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np

import hiirs

__all__ = ["simulate_many"]


def _task(first_row: int, keys: List[str], columns: List[np.ndarray], text: Dict[str, str],
          suspension: str, seeds: List[int], duration: Optional[float], weighting: str,
          config: Any, threads: Optional[int]) -> Dict[str, np.ndarray]:
    designs: Dict[str, Any] = dict(zip(keys, columns))
    designs.update(text)
    try:
        return _broadcast(hiirs.simulate_designs(
            designs, suspension=suspension, seeds=seeds, duration=duration,
            weighting=weighting, config=config, threads=threads,
        ))
    except (ValueError, hiirs.NumericalError) as e:
        # Errors name the row of the task's chunk: name the row of the whole batch.
        message = re.sub(r"^design (\d+)", lambda m: f"design {first_row + int(m.group(1))}", str(e))
        raise type(e)(message) from None


def _broadcast(result: Dict[str, Any]) -> Dict[str, np.ndarray]:
    return {k: np.atleast_1d(np.asarray(v, dtype=np.float64)) for k, v in result.items()}


def simulate_many(
    client: Any,
    designs: Any,
    suspension: str = "hiirs",
    seeds: Union[int, Sequence[int]] = 8,
    first_seed: int = hiirs.DEFAULT_SEED,
    duration: Optional[float] = None,
    weighting: str = "paper",
    config: Any = None,
    chunk_size: int = 1,
    threads_per_task: Optional[int] = 1,
) -> Dict[str, np.ndarray]:
    """The nonlinear indices of many designs (as :func:`hiirs.simulate_designs`), computed
    on the workers of a ``dask.distributed.Client``.

    ``designs`` is a dict of 1-D arrays or a DataFrame (one design per row); the rows are
    sent in tasks of ``chunk_size`` designs, each simulated on every seed on
    ``threads_per_task`` threads (1: one design per worker thread; None: all of the
    worker's cores). Returns a dict of arrays in row order, identical to a serial run. The
    simulation is the full nonlinear HIIRS always, so it takes no ``model``; for the
    frequency-domain models on a cluster, give ``hiirs.pymoo.DesignProblem(model=...)`` an
    ``elementwise_runner``.
    """
    keys, columns, text, _ = hiirs._columns(designs)
    seed_list = hiirs._seeds(seeds, first_seed)
    n = len(columns[0]) if columns else 1
    if chunk_size < 1:
        raise ValueError(f"chunk_size {chunk_size}: need at least one design per task")
    futures = []
    for start in range(0, n, chunk_size):
        part = [c[start:start + chunk_size] for c in columns]
        futures.append(client.submit(
            _task, start, keys, part, text, suspension, seed_list, duration, weighting, config,
            threads_per_task, pure=False,
        ))
    results = client.gather(futures)
    return {k: np.concatenate([r[k] for r in results]) for k in results[0]}
