"""The `model` argument: the HIIRS's frequency-domain model ("linear" or "equivalent", the
config key hiirs.model, docs/model.md §10) chosen per call, the same as choosing it in the
config, and named in the results of the studies."""

import pathlib
import pickle

import numpy as np
import pytest

import hiirs
from conftest import close

EQUIVALENT = {"hiirs.model": "equivalent"}


def same(a, b):
    """Two dicts of indices with the same quantities and bit-identical values."""
    return a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)


def test_equivalent_is_the_configs_equivalent_and_not_the_linear():
    linear = hiirs.evaluate(model="linear")
    equivalent = hiirs.evaluate(model="equivalent")
    assert same(linear, hiirs.evaluate())  # the default model is the linear one
    assert same(equivalent, hiirs.evaluate(config=EQUIVALENT))  # exactly, every quantity
    assert equivalent["ride_comfort"] != linear["ride_comfort"]
    # The rectified circuit's check valves and suction floor stiffen the struts over the
    # linear chain: a rougher ride, within the bounds docs/model.md §10 reports.
    assert equivalent["ride_comfort"] > linear["ride_comfort"]
    assert 2.2 < equivalent["ride_comfort"] < 2.9


def test_model_overrides_the_configs():
    assert same(hiirs.evaluate(config=EQUIVALENT, model="linear"), hiirs.evaluate())


def test_traditional_suspension_has_one_model():
    for suspension in ("ts", "arb"):
        linear = hiirs.evaluate(suspension=suspension, model="linear")
        assert same(hiirs.evaluate(suspension=suspension, model="equivalent"), linear)


@pytest.mark.parametrize("model", ["foo", "Equivalent ", "", 1.0])
def test_bad_model_names_the_key(model):
    with pytest.raises(ValueError, match="hiirs.model"):
        hiirs.evaluate(model=model)
    with pytest.raises(ValueError, match="hiirs.model"):
        hiirs.evaluate({"hiirs.cylinder_bore": np.array([0.03, 0.04])}, model=model)


def test_bad_model_names_the_key_in_every_function():
    calls = [
        lambda: hiirs.response(model="foo"),
        lambda: hiirs.sensitivity(trajectories=2, model="foo"),
        lambda: hiirs.optimize(population=4, generations=1, model="foo"),
        lambda: hiirs.pareto(population=4, generations=1, model="foo"),
    ]
    for call in calls:
        with pytest.raises(ValueError, match="hiirs.model"):
            call()


def test_rows_equal_single_designs():
    bores = np.array([0.03, 0.04, 0.05])
    rows = hiirs.evaluate({"hiirs.cylinder_bore": bores}, model="equivalent")
    linear = hiirs.evaluate({"hiirs.cylinder_bore": bores}, model="linear")
    for i, bore in enumerate(bores):
        single = hiirs.evaluate({"hiirs.cylinder_bore": float(bore)}, model="equivalent")
        for field, value in single.items():
            assert np.array_equal(rows[field][i], value), (field, bore)
        assert rows["ride_comfort"][i] != linear["ride_comfort"][i]


def test_response_follows_the_model():
    linear = hiirs.response(points=50, model="linear")
    equivalent = hiirs.response(points=50, model="equivalent")
    assert np.array_equal(linear["frequency"], equivalent["frequency"])
    assert not np.array_equal(linear["bounce_acceleration"], equivalent["bounce_acceleration"])
    again = hiirs.response(points=50, config=EQUIVALENT)
    assert np.array_equal(again["bounce_acceleration"], equivalent["bounce_acceleration"])


def test_design_problem_evaluates_with_the_model(designs):
    pytest.importorskip("pymoo")
    import hiirs.pymoo

    equivalent = hiirs.pymoo.DesignProblem(model="equivalent")
    linear = hiirs.pymoo.DesignProblem()
    X = np.column_stack([designs[k] for k in equivalent.keys])[:5]
    F = equivalent.evaluate(X)
    assert F.shape == (5, 3)
    assert not np.any(F == linear.evaluate(X))
    direct = hiirs.evaluate({k: X[:, j] for j, k in enumerate(equivalent.keys)}, model="equivalent")
    assert np.array_equal(F[:, 0], direct["ride_comfort"])
    assert np.array_equal(F[:, 2], -direct["harvested_power"])
    # A distributed runner pickles the problem: the model travels with it.
    assert np.array_equal(pickle.loads(pickle.dumps(equivalent)).evaluate(X), F)


def test_design_problem_refuses_a_model_for_the_nonlinear_fidelity():
    pytest.importorskip("pymoo")
    import hiirs.pymoo

    with pytest.raises(ValueError, match="hiirs.model"):
        hiirs.pymoo.DesignProblem(fidelity="nonlinear", model="equivalent")


def test_salib_model(designs):
    pytest.importorskip("SALib")
    import hiirs.salib

    problem = hiirs.salib.problem(parameters=list(hiirs.PAPER_VARIABLES))
    X = np.column_stack([designs[k] for k in problem["names"]])
    Y = hiirs.salib.model(problem, model="equivalent")(X)
    direct = hiirs.evaluate(designs, model="equivalent")
    assert np.array_equal(Y[:, 0], direct["ride_comfort"])
    assert not np.any(Y[:, 0] == hiirs.salib.evaluate(problem, X)[:, 0])


def test_studies_run_on_the_model_and_name_it():
    report = hiirs.optimize(population=4, generations=1, model="equivalent")
    assert report["model"] == "equivalent"
    assert hiirs.optimize(population=4, generations=1)["model"] == "linear"
    initial = hiirs.evaluate(report["initial"]["design"], model="equivalent")
    assert close(initial["ride_comfort"], report["initial"]["indices"]["ride_comfort"])

    front = hiirs.pareto(population=8, generations=2, model="equivalent")
    assert front["model"] == "equivalent"
    again = hiirs.evaluate({k: front["front"][k] for k in hiirs.PAPER_VARIABLES}, model="equivalent")
    assert close(again["ride_comfort"], front["front"]["ride_comfort"])

    screening = hiirs.sensitivity(trajectories=4, model="equivalent")
    assert screening["model"] == "equivalent"
    # The model is the HIIRS's: a traditional suspension is evaluated by the linear one.
    ts = hiirs.optimize(suspension="ts", population=4, generations=1, model="equivalent")
    assert ts["model"] == "linear"


def test_calibration_fits_the_model_and_names_it():
    targets = pathlib.Path(__file__).resolve().parents[3] / "examples" / "paper-targets.toml"
    fit = hiirs.calibrate(targets, generations=1, model="equivalent")
    assert fit["model"] == "equivalent"
    # The fitted configuration reproduces the fit only with the model it was fitted with.
    assert 'model = "equivalent"' in fit["config_toml"]
