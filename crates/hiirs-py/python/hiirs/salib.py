"""SALib on hiirs: :func:`problem` describes config keys as a SALib problem, and
:func:`model` (or :func:`evaluate`) is the vectorised model SALib's own ``sample`` /
``analyze`` run on::

    from SALib.sample import morris as morris_sample
    from SALib.analyze import morris
    import hiirs.salib

    problem = hiirs.salib.problem()                 # the nine parameters of Table 3
    X = morris_sample.sample(problem, 100, num_levels=4, seed=2023)
    Y = hiirs.salib.evaluate(problem, X)           # n × 3: J1, J2, J3
    Si = morris.analyze(problem, X, Y[:, 0], num_levels=4)

or with ``SALib.ProblemSpec``: ``spec.sample_morris(100).evaluate(hiirs.salib.model(spec))``.
"""

from __future__ import annotations

from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

import hiirs
from hiirs import _hiirs

__all__ = ["problem", "evaluate", "model", "paper_parameters"]

OUTPUTS = hiirs.PAPER_OBJECTIVES


def paper_parameters() -> List[Dict[str, Any]]:
    """The nine parameters of the paper's Table 3: key, symbol, lower, upper and the Table 4
    sensitivities (``share``: J1, J2, J3)."""
    return [
        {"key": k, "symbol": s, "lower": lo, "upper": hi, "share": tuple(share)}
        for k, s, lo, hi, share in _hiirs.paper_parameters()
    ]


def problem(
    parameters: Optional[Sequence[str]] = None,
    bounds: Optional[Mapping[str, Tuple[float, float]]] = None,
) -> Dict[str, Any]:
    """A SALib problem dict (``num_vars``, ``names``, ``bounds``) over config keys.

    ``parameters`` default to the nine of Table 3 on their ranges; ``bounds`` is
    ``{key: (lower, upper)}`` and is required for keys outside Table 3.
    """
    table = {p["key"]: (p["lower"], p["upper"]) for p in paper_parameters()}
    names = list(parameters) if parameters is not None else list(table)
    ranges = dict(table)
    ranges.update({k: (float(lo), float(hi)) for k, (lo, hi) in (bounds or {}).items()})
    known = {k.key for k in hiirs.config_keys()}
    for name in names:
        if name not in known:
            raise ValueError(f"unknown key '{name}'")
        if name not in ranges:
            raise ValueError(f"{name} has no default range (Table 3 covers nine keys): give one in bounds")
        lo, hi = ranges[name]
        if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
            raise ValueError(f"bounds of {name}: [{lo}, {hi}] must be finite with lower < upper")
    return {"num_vars": len(names), "names": names, "bounds": [list(ranges[n]) for n in names]}


def evaluate(
    problem: Mapping[str, Any],
    X: Any,
    outputs: Sequence[str] = OUTPUTS,
    suspension: str = "hiirs",
    config: Any = None,
    model: Optional[str] = None,
) -> np.ndarray:
    """The outputs (default J1, J2, J3) of every row of a SALib sample ``X`` (n × num_vars),
    as an n × len(outputs) array, on all cores. ``model`` is the HIIRS's frequency-domain
    model, "linear" or "equivalent" (``hiirs.model``; None keeps the config's, by default
    linear)."""
    X = np.asarray(X, dtype=np.float64)
    names = list(problem["names"])
    if X.ndim != 2 or X.shape[1] != len(names):
        raise ValueError(f"X: expected an n × {len(names)} sample, got shape {X.shape}")
    designs = {name: X[:, j] for j, name in enumerate(names)}
    indices = hiirs.evaluate(designs, suspension=suspension, config=config, model=model)
    return np.column_stack([np.asarray(indices[o]) for o in outputs])


def model(
    problem: Mapping[str, Any],
    outputs: Sequence[str] = OUTPUTS,
    suspension: str = "hiirs",
    config: Any = None,
    model: Optional[str] = None,
) -> Callable[[Any], np.ndarray]:
    """The vectorised model ``X -> Y`` of :func:`evaluate` for ``ProblemSpec.evaluate``;
    ``model`` is the HIIRS's frequency-domain model, as for :func:`evaluate`."""

    def run(X: Any, *args: Any, **kwargs: Any) -> np.ndarray:
        Y = evaluate(
            problem, X, outputs=outputs, suspension=suspension, config=config, model=model
        )
        return Y[:, 0] if len(outputs) == 1 else Y

    return run
