"""pymoo on hiirs.pymoo.DesignProblem: the problem's numbers, and NSGA-II reaching the
front of hiirs.pareto."""

import pickle

import numpy as np
import pytest

import hiirs

pytest.importorskip("pymoo")
import hiirs.pymoo  # noqa: E402
from pymoo.algorithms.moo.nsga2 import NSGA2  # noqa: E402
from pymoo.optimize import minimize  # noqa: E402

POPULATION, GENERATIONS = 40, 60


def test_vectorised_objectives_are_the_indices(designs):
    problem = hiirs.pymoo.DesignProblem()
    assert problem.n_var == 3 and problem.n_obj == 3
    X = np.column_stack([designs[k] for k in problem.keys])
    F = problem.evaluate(X)
    direct = hiirs.evaluate(designs)
    assert np.array_equal(F[:, 0], direct["ride_comfort"])
    assert np.array_equal(F[:, 1], direct["road_holding"])
    assert np.array_equal(F[:, 2], -direct["harvested_power"])  # pymoo minimises


def test_pickles_without_native_state():
    problem = hiirs.pymoo.DesignProblem(objectives=["J1", "roll_acceleration"])
    again = pickle.loads(pickle.dumps(problem))
    x = np.array([[20.0, 0.04, 4e-5]])
    assert np.array_equal(problem.evaluate(x), again.evaluate(x))


def test_log_space_and_bounds():
    problem = hiirs.pymoo.DesignProblem(log_space=True, bounds={"hiirs.cylinder_bore": (0.02, 0.06)})
    assert problem.xl[0] == pytest.approx(np.log(0.5))  # R spans decades: searched in ln R
    assert problem.xl[1] == 0.02  # D_c does not
    values = problem.values(np.array([[np.log(20.0), 0.04, np.log(4e-5)]]))
    assert values["hiirs.external_resistance"][0] == pytest.approx(20.0, rel=1e-12)
    with pytest.raises(ValueError, match="no default range"):
        hiirs.pymoo.DesignProblem(variables=["vehicle.sprung_mass"])
    with pytest.raises(ValueError, match="harvested_power has no meaning for TS"):
        hiirs.pymoo.DesignProblem(suspension="ts")


def test_nsga2_reaches_the_hypervolume_of_hiirs_pareto():
    ours = hiirs.pareto(population=POPULATION, generations=GENERATIONS)
    result = minimize(hiirs.pymoo.DesignProblem(), NSGA2(pop_size=POPULATION),
                      ("n_gen", GENERATIONS + 1), seed=1)
    hv = hiirs.hypervolume(result.F)
    assert hv >= 0.98 * ours["hypervolume"], (hv, ours["hypervolume"])
    # The reported hypervolume is the one of its own front.
    front = ours["front"]
    F = np.column_stack([front["ride_comfort"], front["road_holding"], -front["harvested_power"]])
    assert hiirs.hypervolume(F) == pytest.approx(ours["hypervolume"], rel=1e-12)
