"""pymoo problems on hiirs: :class:`DesignProblem`, whose ``_evaluate`` takes the whole
population at once (all cores, no GIL), so any pymoo algorithm runs at the engine's speed.

The paper's three-objective problem (J1 ride comfort and J2 road holding minimised, J3
harvested power maximised, over R, D_c, q_m on the paper's ranges) is the default::

    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.optimize import minimize
    import hiirs.pymoo

    result = minimize(hiirs.pymoo.DesignProblem(), NSGA2(pop_size=100), ("n_gen", 100), seed=1)

pymoo minimises every objective: maximised indices (J3) are negated in ``F``.

With ``fidelity="nonlinear"`` each design is simulated on seeded random roads (seconds per
design); pass ``elementwise_runner=pymoo.parallelization.dask.DaskParallelization(client)``
to spread the designs over a dask.distributed cluster: the problem pickles without any
native state and the seeds travel with it, so the numbers equal a serial run.
"""

from __future__ import annotations

from typing import Any, Dict, Mapping, Optional, Sequence, Tuple

import numpy as np
from pymoo.core.problem import Problem

import hiirs
from hiirs import _hiirs

__all__ = ["DesignProblem", "default_variables"]

_MAXIMISED = {key for key, _, maximised, _ in _hiirs.studied_indices() if maximised}
_SYMBOLS = {symbol: key for key, symbol, _, _ in _hiirs.studied_indices() if symbol != key}

def default_variables(suspension: str = "hiirs") -> Dict[str, Tuple[float, float]]:
    """The paper's design variables and ranges of a suspension (Tables 5 and 6)."""
    return {k: (lo, hi) for k, lo, hi in _hiirs.default_variables(suspension)}


def _objective(name: str) -> str:
    key = _SYMBOLS.get(name.strip().upper(), name.strip())
    return key


class DesignProblem(Problem):
    """A pymoo problem over hiirs design variables.

    Parameters
    ----------
    objectives:
        Index names (``ride_comfort``/J1, ``road_holding``/J2, ``harvested_power``/J3,
        ``roll_acceleration``, ``bounce_acceleration``); default the paper's three.
    variables:
        Config keys (default: the paper's for the suspension).
    bounds:
        ``{key: (lower, upper)}``, overriding or adding ranges.
    fidelity:
        ``"linear"`` (frequency domain, ~0.1 ms a design) or ``"nonlinear"`` (the time-domain
        model on ``seeds`` seeded roads of ``duration`` s each, averaged).
    model:
        The HIIRS's frequency-domain model of ``fidelity="linear"``, "linear" or "equivalent"
        (the config key ``hiirs.model``; None keeps the config's, by default linear).
    config:
        The base config (None, a dict of dotted keys, or a TOML path).
    log_space:
        Search ranges spanning more than a decade in ln x (``x`` of pymoo is then ln of
        the value; :meth:`values` converts).
    elementwise_runner:
        A pymoo runner (e.g. ``DaskParallelization(client)``): the population is then
        evaluated one design per task.
    """

    def __init__(
        self,
        objectives: Sequence[str] = hiirs.PAPER_OBJECTIVES,
        variables: Optional[Sequence[str]] = None,
        bounds: Optional[Mapping[str, Tuple[float, float]]] = None,
        fidelity: str = "linear",
        config: Any = None,
        suspension: str = "hiirs",
        log_space: bool = False,
        seeds: Any = 8,
        first_seed: int = hiirs.DEFAULT_SEED,
        duration: Optional[float] = None,
        threads: Optional[int] = None,
        model: Optional[str] = None,
        **kwargs: Any,
    ) -> None:
        if fidelity not in ("linear", "nonlinear"):
            raise ValueError(f"fidelity '{fidelity}': expected linear or nonlinear")
        if model is not None and fidelity != "linear":
            raise ValueError(
                f"hiirs.model '{model}': the frequency-domain model applies to fidelity linear; "
                "fidelity nonlinear simulates the full nonlinear HIIRS"
            )
        defaults = default_variables(suspension)
        ranges = dict(defaults)
        ranges.update({k: (float(lo), float(hi)) for k, (lo, hi) in (bounds or {}).items()})
        keys = list(variables) if variables is not None else list(defaults)
        for key in bounds or {}:
            if key not in keys:
                raise ValueError(f"bounds of {key}: {key} is not among the design variables")
        missing = [k for k in keys if k not in ranges]
        if missing:
            raise ValueError(f"{missing[0]} has no default range: give one in bounds")
        self.keys = keys
        self.objectives = [_objective(o) for o in objectives]
        self.suspension = suspension
        self.fidelity = fidelity
        self.config = config
        self.model = model
        self.seeds = hiirs._seeds(seeds, first_seed)
        self.duration = duration
        self.threads = threads
        self.variables = [
            (k, ranges[k][0], ranges[k][1],
             bool(log_space and ranges[k][0] > 0 and ranges[k][1] / ranges[k][0] > 10))
            for k in keys
        ]
        self._native_problem = None
        xl, xu = self._native().search_bounds()  # checks keys, ranges and objectives
        if "elementwise_runner" in kwargs:
            kwargs.setdefault("elementwise", True)
        kwargs.setdefault("exclude_from_serialization", ["_native_problem"])
        super().__init__(
            n_var=len(keys), n_obj=len(self.objectives), xl=np.array(xl), xu=np.array(xu),
            **kwargs,
        )

    def _native(self) -> "_hiirs.Problem":
        # Built once per process (not pickled: a worker rebuilds it on first use).
        if getattr(self, "_native_problem", None) is None:
            self._native_problem = _hiirs.Problem(
                self.variables, self.objectives, self.suspension, self.config,
                hiirs._with_model(self.model),
            )
        return self._native_problem

    def values(self, x: Any) -> Dict[str, np.ndarray]:
        """The config values of search-space points (``n × n_var``), as ``{key: array}``."""
        x = np.ascontiguousarray(np.atleast_2d(np.asarray(x, dtype=np.float64)))
        v = self._native().values(x)
        return {k: v[:, j].copy() for j, k in enumerate(self.keys)}

    def _evaluate(self, x: Any, out: Dict[str, Any], *args: Any, **kwargs: Any) -> None:
        X = np.ascontiguousarray(np.atleast_2d(np.asarray(x, dtype=np.float64)))
        if self.fidelity == "linear":
            F = self._native().evaluate(X)
        else:
            indices = hiirs.simulate_designs(
                self.values(X), suspension=self.suspension, seeds=self.seeds,
                duration=self.duration, config=self.config, threads=self.threads,
            )
            F = np.column_stack([
                -np.asarray(indices[o]) if o in _MAXIMISED else np.asarray(indices[o])
                for o in self.objectives
            ])
        out["F"] = F if np.ndim(x) == 2 else F[0]
