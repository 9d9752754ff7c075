"""SALib's own Morris sampling and analysis on hiirs.salib agree with hiirs.sensitivity."""

import numpy as np
import pytest

import hiirs
import hiirs.salib

SALib = pytest.importorskip("SALib")
from SALib.analyze import morris as morris_analyze  # noqa: E402
from SALib.sample import morris as morris_sample  # noqa: E402

TRAJECTORIES = 60


def test_problem_is_table_3():
    problem = hiirs.salib.problem()
    assert problem["num_vars"] == 9
    assert all(lo < hi for lo, hi in problem["bounds"])
    with pytest.raises(ValueError, match="no default range"):
        hiirs.salib.problem(["vehicle.sprung_mass"])
    with pytest.raises(ValueError, match="unknown key"):
        hiirs.salib.problem(["hiirs.nope"], bounds={"hiirs.nope": (0, 1)})


def test_model_is_evaluate():
    problem = hiirs.salib.problem(["hiirs.cylinder_bore"], bounds={"hiirs.cylinder_bore": (0.02, 0.06)})
    X = np.array([[0.03], [0.05]])
    Y = hiirs.salib.model(problem)(X)
    direct = hiirs.evaluate({"hiirs.cylinder_bore": X[:, 0]})
    assert np.array_equal(Y[:, 0], direct["ride_comfort"])
    assert np.array_equal(Y[:, 2], direct["harvested_power"])


@pytest.mark.parametrize("output", [0, 1, 2])
def test_morris_shares_agree_within_sampling_error(output):
    problem = hiirs.salib.problem()
    X = morris_sample.sample(problem, TRAJECTORIES, num_levels=4, seed=7)
    Y = hiirs.salib.evaluate(problem, X)
    si = morris_analyze.analyze(problem, X, Y[:, output], num_levels=4, seed=7)
    ours = hiirs.sensitivity(trajectories=TRAJECTORIES, levels=4, seed=2023)
    name = hiirs.PAPER_OBJECTIVES[output]
    table = ours["indices"][name]
    salib_share = si["mu_star"] / si["mu_star"].sum()
    # Sampling error of each share from the two bootstrap half-widths of μ*.
    error = si["mu_star_conf"] / si["mu_star"].sum() + table["mu_star_conf"] / table["mu_star"].sum()
    assert np.all(np.abs(salib_share - table["share"]) <= error + 0.01), (salib_share, table["share"], error)
    # The most influential parameter is the same.
    assert np.argmax(salib_share) == np.argmax(table["share"])
