"""hiirs — hydraulically interconnected regenerative suspensions at Rust speed.

The study of Guo et al., *Electronics* 2023, 12, 891 (half-car with a traditional
suspension "ts", an anti-roll bar "arb", or the hydraulically interconnected regenerative
suspension "hiirs") as Python functions on dicts and numpy arrays:

* :func:`evaluate` — the linear (frequency-domain) indices of one design or of many
  (a dict of 1-D arrays or a pandas DataFrame), on all cores;
* :func:`cornering` — the roll gradient, the step steer and the sine steer of one design;
* :func:`response` — PSDs and frequency responses; :func:`simulate` — one nonlinear
  time-domain run; :func:`simulate_designs` — nonlinear indices of many designs averaged
  over seeded roads;
* :func:`sensitivity`, :func:`optimize`, :func:`pareto` — the study's Morris/Sobol'
  screening, genetic algorithm and NSGA-II front;
* :mod:`hiirs.pymoo`, :mod:`hiirs.salib`, :mod:`hiirs.distributed` — adapters for pymoo,
  SALib and dask.distributed.

A *design* is a mapping of dotted config keys (see :func:`config_keys`) to values, e.g.
``{"hiirs.cylinder_bore": 0.04, "hiirs.external_resistance": 20.0}``; keys not given keep
the value of the base ``config`` (default: the paper's vehicle on a class-C road at 20 m/s).

Errors: bad input raises :class:`ValueError` naming the key (and the design's row); a
numerical failure raises :class:`NumericalError`; Ctrl-C interrupts long calls.
"""

from __future__ import annotations

from collections import namedtuple
from collections.abc import Mapping
import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _hiirs
from ._hiirs import DEFAULT_SEED, NumericalError

__all__ = [
    "DEFAULT_SEED",
    "NumericalError",
    "KeyInfo",
    "config_keys",
    "IndexField",
    "index_fields",
    "default_config",
    "evaluate",
    "response",
    "cornering",
    "simulate",
    "simulate_designs",
    "control",
    "CONTROLLERS",
    "sensitivity",
    "optimize",
    "pareto",
    "calibrate",
    "PAPER_OBJECTIVES",
    "PAPER_VARIABLES",
    "MODELS",
]

#: The paper's three objectives: J1 ride comfort (m/s², minimised), J2 road holding
#: (N, minimised), J3 harvested power (W, maximised).
PAPER_OBJECTIVES = tuple(key for key, _, _, paper in _hiirs.studied_indices() if paper)

#: The paper's HIIRS design variables and ranges (Tables 5, 6): R, D_c, q_m.
PAPER_VARIABLES = {k: (lo, hi) for k, lo, hi in _hiirs.default_variables("hiirs")}

KeyInfo = namedtuple("KeyInfo", ["key", "default", "unit", "meaning"])
KeyInfo.__doc__ = "A numeric config key: its name, default value, unit and meaning."

#: A base config: None (the defaults), a dict of dotted keys, or the path of a TOML file.
Config = Any

#: The frequency-domain models of the HIIRS (the config key ``hiirs.model``, docs/model.md §10).
MODELS = ("linear", "equivalent")


def _with_model(
    model: Optional[str], extra: Optional[Mapping[str, Any]] = None
) -> Optional[Dict[str, Any]]:
    """The keys set over the base config: ``extra`` and, when a model is chosen, ``hiirs.model``
    (checked by the config like any text key). None when there are none."""
    out: Dict[str, Any] = dict(extra or {})
    if model is not None:
        if not isinstance(model, str):
            raise ValueError(f"hiirs.model = {model!r}: expected \"linear\" or \"equivalent\"")
        out["hiirs.model"] = model
    return out or None


def config_keys() -> List[KeyInfo]:
    """Every numeric config key as ``KeyInfo(key, default, unit, meaning)``.

    ``road.class`` (a letter "A" to "H") is a key too; setting it sets the roughness.
    """
    return [KeyInfo(*row) for row in _hiirs.config_keys()]


IndexField = namedtuple("IndexField", ["key", "unit", "meaning"])
IndexField.__doc__ = "A quantity of the linear indices: its name in the results, unit and meaning."


def index_fields() -> List[IndexField]:
    """Every quantity :func:`evaluate` returns as ``IndexField(key, unit, meaning)``, in the
    order of its dicts (and of ``hiirs evaluate --json``)."""
    return [IndexField(*row) for row in _hiirs.index_fields()]


def default_config() -> Dict[str, Any]:
    """The default config as ``{key: value}`` (per-side keys only where the sides differ)."""
    return dict(_hiirs.default_config())


def _columns(designs: Any) -> Tuple[List[str], List[np.ndarray], Dict[str, str], bool]:
    """Splits designs into numeric columns, text values (for every design) and whether all
    values were scalars. Scalars are broadcast to the length of the arrays."""
    if designs is None:
        designs = {}
    if hasattr(designs, "columns") and hasattr(designs, "to_numpy"):  # a pandas DataFrame
        items = [(str(c), designs[c].to_numpy()) for c in designs.columns]
    elif isinstance(designs, Mapping):
        items = list(designs.items())
    else:
        raise TypeError(
            "designs: expected a dict of dotted keys or a pandas DataFrame, "
            f"got {type(designs).__name__}"
        )
    text: Dict[str, str] = {}
    values: List[Tuple[str, np.ndarray]] = []
    length: Optional[Tuple[str, int]] = None
    for key, value in items:
        if not isinstance(key, str):
            raise ValueError(f"design key {key!r}: expected a dotted config key (a string)")
        if isinstance(value, str):
            text[key] = value
            continue
        if isinstance(value, np.ndarray) and value.dtype.kind in "OUS":
            # A text column (road.class in a DataFrame): one value for every design.
            distinct = set(value.tolist())
            if len(distinct) == 1 and isinstance(next(iter(distinct)), str):
                text[key] = next(iter(distinct))
                continue
            if not all(isinstance(v, (int, float, np.number)) for v in distinct):
                raise ValueError(
                    f"{key}: a text value must be the same for every design "
                    f"(got {len(distinct)} different); vary a numeric key such as road.roughness"
                )
        try:
            array = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"{key}: expected a number or a 1-D array of numbers, got {value!r}") from None
        if array.ndim > 1:
            raise ValueError(f"{key}: expected a number or a 1-D array, got a {array.ndim}-D array")
        if array.ndim == 1:
            if length is None:
                length = (key, len(array))
            elif len(array) != length[1]:
                raise ValueError(
                    f"{key} has {len(array)} values but {length[0]} has {length[1]}: "
                    "every key needs one value per design"
                )
        values.append((key, array))
    scalar = length is None
    n = 1 if scalar else length[1]
    keys = [k for k, _ in values]
    columns = [np.ascontiguousarray(np.broadcast_to(a, (n,))) for _, a in values]
    return keys, columns, text, scalar


def _scalar(result: Dict[str, np.ndarray]) -> Dict[str, Any]:
    return {k: (float(v[0]) if v.ndim == 1 else v[0].copy()) for k, v in result.items()}


def evaluate(
    designs: Any = None,
    suspension: str = "hiirs",
    config: Config = None,
    model: Optional[str] = None,
) -> Dict[str, Any]:
    """The linear (frequency-domain) indices of one design or of many.

    ``designs`` is a dict of dotted config keys to numbers (one design), a dict of keys to
    1-D numpy arrays of equal length (one design per row; scalars are shared by all rows),
    or a pandas DataFrame with keys as columns. A text value (``"road.class": "D"``)
    applies to every design. ``suspension`` is "ts", "arb" or "hiirs"; ``config`` the base
    (None: defaults; a dict of keys; or the path of a TOML file). ``model`` is the HIIRS's
    frequency-domain model, "linear" or "equivalent" (the config key ``hiirs.model``; None
    keeps the config's, by default linear).

    Returns the indices of ``hiirs evaluate --json`` as a dict, one entry per quantity of
    :func:`index_fields` (``ride_comfort`` J1 in m/s², ``road_holding`` J2 in N,
    ``harvested_power`` J3 in W and 0 for ts and arb, …): floats for one design of scalars
    (an array quantity as a 1-D array), numpy arrays of one value per row otherwise (an
    array quantity n × its length: ``motor_flow_rms`` n × 2, left and right). Runs on all
    cores without the GIL.

    Raises ValueError naming the key (and the row) for bad input, NumericalError when the
    model fails for a design.
    """
    if type(designs) is dict and all(type(v) is float or type(v) is int for v in designs.values()):
        # One design of plain numbers: no arrays on the way in or out.
        return _hiirs.evaluate_design(
            list(designs), list(designs.values()), suspension, config, _with_model(model)
        )
    keys, columns, text, scalar = _columns(designs)
    result = _hiirs.evaluate_columns(keys, columns, suspension, config, _with_model(model, text))
    return _scalar(result) if scalar else result


def response(
    design: Optional[Mapping] = None,
    suspension: str = "hiirs",
    points: int = 400,
    config: Config = None,
    model: Optional[str] = None,
) -> Dict[str, Any]:
    """PSDs and frequency responses of one design on its road (the data of the paper's
    Figs. 6–8, 11).

    Returns ``frequency`` (Hz, ``points`` log-spaced over the band) and the PSDs
    ``bounce_acceleration``, ``bounce_acceleration_weighted`` ((m/s²)²/Hz),
    ``roll_acceleration``, ``roll_acceleration_weighted`` ((rad/s²)²/Hz),
    ``tire_load_left``, ``tire_load_right`` (N²/Hz), ``motor_flow_left``,
    ``motor_flow_right`` ((m³/s)²/Hz), and ``magnitude`` (4 × 2 × points: ``|H|`` of each
    degree of freedom in ``dof_names`` to each road input in ``input_names``). ``model`` is
    the HIIRS's frequency-domain model, "linear" or "equivalent" (the config key
    ``hiirs.model``; None keeps the config's, by default linear).
    """
    extra = _with_model(model, _scalar_design(design))
    return _hiirs.response(suspension, int(points), config, extra)


def cornering(
    design: Optional[Mapping] = None,
    suspension: str = "hiirs",
    config: Config = None,
    model: Optional[str] = None,
) -> Dict[str, Any]:
    """The cornering of one design (as ``hiirs evaluate --input cornering``): the roll plane
    under a lateral acceleration on a flat road (docs/model.md §11).

    Returns the figures of ``hiirs evaluate --input cornering --json`` as floats:
    ``roll_gradient`` (deg/g), the step steer's ``steady_roll``, ``peak_roll`` (deg),
    ``overshoot`` (–), ``settling_time`` (s), ``peak_roll_rate`` (deg/s),
    ``peak_load_transfer`` (N), ``load_transfer_ratio`` (–), and the sine steer's
    ``sine_peak_gain`` (deg/g) at ``sine_peak_frequency`` (Hz); and as numpy arrays the step
    steer's history ``time`` (s), ``roll`` (deg), ``roll_rate`` (deg/s), ``load_transfer``
    (N) and the sine steer's ``sine_frequency`` (Hz), ``sine_gain`` (deg/g), ``sine_phase``
    (deg). The step is the config's ``cornering.*`` keys. ``model`` is the HIIRS's model,
    "linear" or "equivalent" (``hiirs.model``; None keeps the config's).
    """
    extra = _with_model(model, _scalar_design(design))
    return _hiirs.cornering(suspension, config, extra)


def _scalar_design(design: Optional[Mapping]) -> Dict[str, Any]:
    if design is None:
        return {}
    if not isinstance(design, Mapping):
        raise TypeError(f"design: expected a dict of dotted keys, got {type(design).__name__}")
    out: Dict[str, Any] = {}
    for key, value in design.items():
        if isinstance(value, str):
            out[key] = value
            continue
        array = np.asarray(value, dtype=np.float64)
        if array.ndim != 0:
            raise ValueError(f"{key}: expected one number for one design, got an array")
        out[key] = float(array)
    return out


def simulate(
    design: Optional[Mapping] = None,
    suspension: str = "hiirs",
    input: str = "road",
    duration: Optional[float] = None,
    seed: int = DEFAULT_SEED,
    frequency: float = 3.0,
    amplitude: float = 0.007,
    height: Optional[float] = None,
    length: float = 0.5,
    tracks: Optional[str] = None,
    weighting: str = "paper",
    config: Config = None,
) -> Dict[str, Any]:
    """One run of the nonlinear time-domain model (as ``hiirs simulate``): the full
    nonlinear HIIRS always, so it takes no ``model`` (``hiirs.model`` does not apply).

    ``input`` is "road" (seeded random two-track road of the config's class and speed),
    "sine" (``frequency`` Hz, ``amplitude`` m), "step" (``height`` m, default 0.02),
    "bump" (``height`` default 0.05 m, ``length`` m) or "cornering" (the step steer of the
    ``cornering.*`` keys on a flat road, docs/model.md §11); ``tracks`` "in-phase",
    "anti-phase" or "left"; ``duration`` the analysed record (default:
    ``simulation.duration`` for the road, ``cornering.duration`` for cornering, 5 s
    otherwise); ``weighting`` "paper" or "iso" for J1.

    Returns ``indices`` (ride_comfort, road_holding, harvested_power, …), ``energy`` (the
    energy balance), ``stats`` (integrator work), ``seed``, ``duration``, ``warmup``, ``dt``
    and ``record``: numpy time histories ``time``, ``bounce``, ``roll``,
    ``bounce_acceleration``, ``roll_acceleration``, ``motor_speed``, ``harvested_power`` and
    the two-row ``road``, ``tire_load``, ``compression``, ``strut_force``,
    ``manifold_pressure`` (HP, LP) and four-row ``chamber_pressure``; ``roll_rate`` always,
    and in a corner ``lateral_acceleration`` and ``load_transfer``. A cornering run also
    returns ``cornering``: the step steer's ``steady_roll``, ``peak_roll`` (deg),
    ``overshoot``, ``settling_time`` (s), ``peak_roll_rate`` (deg/s), ``peak_load_transfer``
    (N), ``load_transfer_ratio``, ``settled``, and ``roll_gradient_0_3g``,
    ``roll_gradient_0_6g`` (deg/g, None when the roll did not settle) with ``roll_gradients``.
    A road run also returns ``record_resolution``: how far a record of this length reads
    the car's stationary J1, J2 and accelerations in expectation, by the linear model
    (``ride_comfort``, ``road_holding``, ``bounce_acceleration``, ``roll_acceleration`` as
    relative errors; ``period`` s, ``lines``, and ``resolving_period``, the doubled record
    within 2 %, when this one is not).
    """
    extra = _scalar_design(design)
    return _hiirs.simulate(
        suspension, input, duration, int(seed), float(frequency), float(amplitude), height,
        float(length), tracks, weighting, config, extra or None,
    )


#: The controllers of the generator's load :func:`control` takes (``hiirs control
#: --controller``).
CONTROLLERS = tuple(_hiirs.controllers())


def control(
    design: Optional[Mapping] = None,
    controller: str = "constant",
    input: str = "road",
    duration: Optional[float] = None,
    seed: int = DEFAULT_SEED,
    frequency: float = 3.0,
    amplitude: float = 0.007,
    height: Optional[float] = None,
    length: float = 0.5,
    tracks: Optional[str] = None,
    weighting: str = "paper",
    config: Config = None,
) -> Dict[str, Any]:
    """The HIIRS in the nonlinear model with its generator's load set by ``controller`` (as
    ``hiirs control``; one of :data:`CONTROLLERS`), at ``control.rate`` with zero-order
    hold. It takes :func:`simulate`'s arguments but ``suspension`` (always the HIIRS) and
    inputs "road", "sine", "step" or "bump". The gains, the sensors and the converter are
    config keys ``control.*`` in ``design`` or ``config`` (e.g.
    ``{"control.skyhook_damping": 4000}``; :func:`config_keys` lists them).

    Returns the dict of ``hiirs control --json``: :func:`simulate`'s ``indices``,
    ``energy``, ``stats``, ``seed``, ``duration``, ``warmup``, ``dt``, and ``parameters``,
    with ``net_power`` (W: the converter's efficiency times J3 less the controller's
    consumption), ``self_powered`` (net power ≥ 0) and ``control`` (the controller, its
    electrical budget, the shares of time at the short and the open circuit, the range of
    the load commanded, ``inf`` the open circuit). ``record`` holds :func:`simulate`'s time
    histories and ``load``: each motor's commanded load at each time, Ω (``inf`` the open
    circuit; one row with the shared motor, two with ``simulation.shared_motor = 0``).
    A controller not in :data:`CONTROLLERS` raises ValueError naming it.
    """
    extra = _scalar_design(design)
    return _hiirs.control(
        controller, input, duration, int(seed), float(frequency), float(amplitude), height,
        float(length), tracks, weighting, config, extra or None,
    )


def _seeds(seeds: Union[int, Sequence[int]], first_seed: int) -> List[int]:
    if isinstance(seeds, (int, np.integer)):
        if seeds < 1:
            raise ValueError(f"seeds {seeds}: need at least one road")
        return [int(first_seed) + k for k in range(int(seeds))]
    out = [int(s) for s in seeds]
    if not out:
        raise ValueError("seeds: need at least one road")
    return out


def simulate_designs(
    designs: Any = None,
    suspension: str = "hiirs",
    seeds: Union[int, Sequence[int]] = 8,
    first_seed: int = DEFAULT_SEED,
    duration: Optional[float] = None,
    weighting: str = "paper",
    config: Config = None,
    threads: Optional[int] = None,
) -> Dict[str, Any]:
    """The nonlinear indices of one design or many (``designs`` as for :func:`evaluate`),
    each the mean over seeded random roads: the full nonlinear HIIRS always, so it takes no
    ``model`` (``hiirs.model`` does not apply).

    ``seeds`` is a number of roads (seeds ``first_seed``, ``first_seed + 1``, …) or the list
    of seeds; ``duration`` the record per road (default ``simulation.duration``, 60 s).
    Every (design, road) pair is one task on ``threads`` threads (default: all cores). The
    same seeds give the same numbers on any machine, in any order, so a distributed run
    (:func:`hiirs.distributed.simulate_many`) equals this one.

    Returns ``ride_comfort``, ``road_holding``, ``road_holding_right``, ``harvested_power``,
    ``bounce_acceleration``, ``roll_acceleration``, their ``_rms`` forms,
    ``road_holding_rms``, ``motor_speed_mean``, ``motor_speed_rms`` (means over the roads)
    and ``min_pressure``, ``max_pressure`` (extremes over the roads).
    """
    keys, columns, text, scalar = _columns(designs)
    result = _hiirs.simulate_columns(
        keys, columns, suspension, _seeds(seeds, first_seed), duration, weighting, config,
        text or None, threads,
    )
    return _scalar(result) if scalar else result


def _bounds(bounds: Optional[Mapping]) -> List[Tuple[str, float, float]]:
    if bounds is None:
        return []
    if not isinstance(bounds, Mapping):
        raise TypeError("bounds: expected a dict {key: (lower, upper)}")
    out = []
    for key, pair in bounds.items():
        try:
            lower, upper = pair
            out.append((str(key), float(lower), float(upper)))
        except (TypeError, ValueError):
            raise ValueError(f"bounds of {key}: expected (lower, upper), got {pair!r}") from None
    return out


def sensitivity(
    method: str = "morris",
    parameters: Optional[Sequence[str]] = None,
    bounds: Optional[Mapping] = None,
    trajectories: Optional[int] = None,
    samples: Optional[int] = None,
    levels: Optional[int] = None,
    pool: Optional[int] = None,
    seed: int = DEFAULT_SEED,
    scale: str = "uniform",
    suspension: str = "hiirs",
    config: Config = None,
    model: Optional[str] = None,
) -> Dict[str, Any]:
    """Morris screening (the paper's §4, Table 4) or Sobol' indices of J1, J2 (and J3 for
    the HIIRS) over a box of config keys (as ``hiirs sensitivity``).

    ``parameters`` default to the nine of Table 3 on their ranges; ``bounds`` is
    ``{key: (lower, upper)}`` (required for keys outside Table 3). Morris: ``trajectories``
    r (100), ``levels`` p (4), ``pool`` (Campolongo's optimisation); Sobol':
    ``samples`` N (1024). ``scale`` "uniform" or "log". ``model`` is the HIIRS's
    frequency-domain model, "linear" or "equivalent" (the config key ``hiirs.model``; None
    keeps the config's, by default linear).

    Returns ``method``, ``suspension``, ``model`` (the model used: ``hiirs.model`` for the
    HIIRS, ``"linear"`` for TS and ARB), ``parameters``, ``objectives``, ``points`` (n × k design),
    ``outputs`` (n × objectives) and ``indices[objective]``: for Morris arrays ``mu``,
    ``mu_star``, ``sigma``, ``mu_star_conf``, ``share`` (μ*/Σμ*, the paper's
    "sensitivity"), ``rank``, ``cumulative_share`` (and ``paper_share`` for Table 3's
    case); for Sobol' ``first_order``, ``total_order`` and their ``_conf`` half-widths.
    """
    return _hiirs.sensitivity(
        method, list(parameters or []), _bounds(bounds), trajectories, samples, levels, pool,
        int(seed), scale, suspension, config, _with_model(model),
    )


def optimize(
    objective: str = "ride_comfort",
    suspension: str = "hiirs",
    variables: Optional[Sequence[str]] = None,
    bounds: Optional[Mapping] = None,
    log_space: bool = False,
    population: int = 40,
    generations: int = 60,
    seed: int = DEFAULT_SEED,
    config: Config = None,
    model: Optional[str] = None,
) -> Dict[str, Any]:
    """The genetic algorithm on one index of one suspension (the paper's §5.1, Tables 5–7;
    as ``hiirs optimize``).

    ``variables`` default to the paper's for the suspension (TS: damping; ARB: damping and
    bar stiffness; HIIRS: R, D_c, q_m) on their ranges; ``bounds`` overrides ranges;
    ``log_space`` searches ranges spanning decades in ln x. ``model`` is the HIIRS's
    frequency-domain model, "linear" or "equivalent" (the config key ``hiirs.model``; None
    keeps the config's, by default linear).

    Returns the JSON of ``hiirs optimize`` as a dict (``initial`` and ``best`` designs with
    their indices, ``evaluations``, ``paper`` values for the paper's cases, ``feasible`` and
    ``least_violation``), ``model`` (the model used: ``hiirs.model`` for the HIIRS,
    ``"linear"`` for TS and ARB) and ``history``
    (``generation``, ``evaluations`` and the ``best`` index value per generation, arrays).
    """
    return _hiirs.optimize(
        objective, suspension, list(variables or []), _bounds(bounds), bool(log_space),
        int(population), int(generations), int(seed), config, _with_model(model),
    )


def pareto(
    variables: Optional[Sequence[str]] = None,
    bounds: Optional[Mapping] = None,
    log_space: bool = False,
    population: int = 100,
    generations: int = 100,
    seed: int = DEFAULT_SEED,
    config: Config = None,
    model: Optional[str] = None,
) -> Dict[str, Any]:
    """The NSGA-II front of the HIIRS over J1, J2 (minimised) and J3 (maximised), the
    paper's §5.2 (Table 8; as ``hiirs pareto``). ``model`` is the HIIRS's frequency-domain
    model, "linear" or "equivalent" (the config key ``hiirs.model``; None keeps the
    config's, by default linear).

    Returns ``front`` (a dict of arrays: the design variables and every index of each
    distinct design of the first front, by ascending J1), ``extremes`` (rows of X1, X2, X3:
    best J1, J2, J3), ``hypervolume`` (normalised with fixed bounds J1 ∈ [0.5, 3] m/s²,
    J2 ∈ [1500, 4500] N, J3 ∈ [0, 400] W), ``hypervolume_history``, ``correlations``
    (Spearman's ρ of J1–J2, J1–J3, J2–J3), ``ts_optima`` (the J1- and J2-optimal
    traditional suspensions), ``generations``, ``evaluations``, ``seed``, ``feasible`` and
    ``least_violation`` (always true and 0: this search has no constraints) and ``model``
    (the model used).
    """
    return _hiirs.pareto(
        list(variables or []), _bounds(bounds), bool(log_space), int(population),
        int(generations), int(seed), config, _with_model(model),
    )


def calibrate(
    targets: Union[str, "os.PathLike[str]"],
    suspension: str = "hiirs",
    parameters: Optional[Sequence[str]] = None,
    bounds: Optional[Mapping] = None,
    seed: int = DEFAULT_SEED,
    generations: int = 30,
    config: Config = None,
    model: Optional[str] = None,
) -> Dict[str, Any]:
    """Fits the model's unmeasured parameters (docs/model.md §6) to measured or published indices
    and tells what the targets cannot determine (as ``hiirs calibrate``).

    ``targets`` is the path of a targets TOML file (``[[case]]`` tables with a ``design`` and
    ``measured`` indices; see docs/calibration.md). ``parameters`` default to the
    identifiable assumptions of the suspension, ``bounds`` overrides their ranges. ``model``
    is the HIIRS's frequency-domain model, "linear" or "equivalent" (the config key
    ``hiirs.model``; None keeps the config's, by default linear).

    Returns the JSON of ``hiirs calibrate --json`` as a dict: the fitted ``parameters`` with
    standard errors and identifiability, the residual of every measured index, the weak
    directions, ``config_toml``, a configuration ready for ``--config``, and ``model`` (for
    the HIIRS: the model used).
    """
    path = os.fspath(targets)
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise ValueError(f"cannot read {path}: {e.strerror}") from None
    return _hiirs.calibrate(
        text, path, suspension, list(parameters or []), _bounds(bounds), int(seed),
        int(generations), config, _with_model(model),
    )


def hypervolume(objectives: Any) -> float:
    """The normalised hypervolume of ``n × 3`` minimised objectives (J1, J2, −J3) with the
    fixed bounds of :func:`pareto` (so values from pymoo and from :func:`pareto` compare)."""
    points = np.ascontiguousarray(np.asarray(objectives, dtype=np.float64))
    if points.ndim != 2 or points.shape[1] != 3:
        raise ValueError("objectives: expected an n × 3 array (J1, J2, −J3)")
    return _hiirs.normalised_hypervolume(points)


__all__.append("hypervolume")
