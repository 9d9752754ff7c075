"""Beyond one machine: a dask LocalCluster of two worker processes on loopback."""

import numpy as np
import pytest

import hiirs

distributed = pytest.importorskip("distributed")
import hiirs.distributed  # noqa: E402


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
        dashboard_address=None,
    )
    with distributed.Client(cluster) as client:
        yield client
    cluster.close()


def test_simulate_many_is_identical_to_serial(client):
    designs = {"hiirs.cylinder_bore": np.linspace(0.03, 0.05, 4),
               "hiirs.external_resistance": np.array([5.0, 20.0, 60.0, 150.0])}
    spread = hiirs.distributed.simulate_many(client, designs, seeds=2, duration=2.0)
    serial = hiirs.simulate_designs(designs, seeds=2, duration=2.0, threads=1)
    assert sorted(spread) == sorted(serial)
    for key in serial:
        assert np.array_equal(spread[key], serial[key]), key


def test_short_nonlinear_front_under_dask(client):
    pytest.importorskip("pymoo")
    import hiirs.pymoo
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.optimize import minimize
    from pymoo.parallelization.dask import DaskParallelization

    problem = hiirs.pymoo.DesignProblem(
        fidelity="nonlinear", seeds=1, duration=2.0, threads=1,
        elementwise_runner=DaskParallelization(client),
    )
    result = minimize(problem, NSGA2(pop_size=4), ("n_gen", 2), seed=3)
    F = np.atleast_2d(result.F)
    assert F.shape[1] == 3 and np.all(np.isfinite(F))
    assert np.all(F[:, :2] > 0) and np.all(F[:, 2] < 0)  # J3 is maximised: negated for pymoo
    # The front's values are those of a serial nonlinear evaluation of its designs.
    serial = hiirs.pymoo.DesignProblem(fidelity="nonlinear", seeds=1, duration=2.0)
    assert np.array_equal(serial.evaluate(np.atleast_2d(result.X)), F)
