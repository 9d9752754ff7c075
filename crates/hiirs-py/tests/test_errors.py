"""Bad input is a ValueError naming the key (and the row); a numerical failure its own
class; Ctrl-C interrupts a long call; nothing panics through into Python."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import hiirs


def test_unknown_key_names_it_and_suggests():
    with pytest.raises(ValueError, match=r"hiirs\.cylinder_bor.*did you mean 'hiirs\.cylinder_bore'"):
        hiirs.evaluate({"hiirs.cylinder_bor": 0.04})


def test_mismatched_lengths_name_both_keys():
    with pytest.raises(ValueError, match=r"hiirs\.external_resistance has 1 values but hiirs\.cylinder_bore has 2"):
        hiirs.evaluate({"hiirs.cylinder_bore": [0.04, 0.05], "hiirs.external_resistance": [1.0]})


def test_nan_names_the_key_and_the_row():
    with pytest.raises(ValueError, match=r"design 2: hiirs\.cylinder_bore = NaN"):
        hiirs.evaluate({"hiirs.cylinder_bore": [0.04, 0.05, np.nan]})


def test_out_of_range_value_names_the_key_and_the_row():
    with pytest.raises(ValueError, match=r"design 1: hiirs\.cylinder_bore = -0\.05"):
        hiirs.evaluate({"hiirs.cylinder_bore": [0.04, -0.05]})


def test_text_and_shape_errors():
    with pytest.raises(ValueError, match="road.class"):
        hiirs.evaluate({"road.class": "Z"})
    with pytest.raises(ValueError, match=r"hiirs\.cylinder_bore: expected a number or a 1-D array, got a 2-D"):
        hiirs.evaluate({"hiirs.cylinder_bore": np.ones((2, 2))})
    with pytest.raises(ValueError, match=r"hiirs\.cylinder_bore: expected a number"):
        hiirs.evaluate({"hiirs.cylinder_bore": object()})
    with pytest.raises(ValueError, match="unknown suspension 'hirs'"):
        hiirs.evaluate(suspension="hirs")


def test_bad_settings_speak_of_the_keywords():
    with pytest.raises(ValueError, match=r"^population 2: need at least 4$"):
        hiirs.optimize(population=2)
    with pytest.raises(ValueError, match="hiirs.cylinder_bore"):
        hiirs.sensitivity(bounds={"hiirs.cylinder_bore": (0.05, 0.01)})
    with pytest.raises(ValueError, match="points 1"):
        hiirs.response(points=1)
    with pytest.raises(ValueError, match="unknown input 'ramp'"):
        hiirs.simulate(input="ramp")


def test_numerical_error_is_its_own_class():
    assert issubclass(hiirs.NumericalError, RuntimeError)
    assert not issubclass(hiirs.NumericalError, ValueError)
    # A failing optimiser's own error passes through as NumericalError, never as a number
    # or a panic: an unstable design (a negative hydraulic stiffness) cannot be evaluated.
    with pytest.raises((hiirs.NumericalError, ValueError)) as caught:
        hiirs.evaluate({"vehicle.tire_stiffness": [2e5, -1.0]})
    assert "vehicle.tire_stiffness" in str(caught.value)


def test_ctrl_c_interrupts_a_long_call():
    # Forty nonlinear runs take tens of seconds; SIGINT after 0.5 s must end the call soon.
    # Python's own handler for the test's duration: a shell that starts the tests in the
    # background (`cmd &` without job control) hands them SIGINT ignored.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            hiirs.simulate_designs({"hiirs.cylinder_bore": np.linspace(0.02, 0.06, 20)}, seeds=2, duration=5.0)
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    elapsed = time.perf_counter() - start
    assert elapsed < 10.0, elapsed
    # The engine is usable again afterwards.
    assert hiirs.evaluate()["ride_comfort"] > 0


@pytest.mark.parametrize("call", [
    lambda: hiirs.response(points=10**9),
    lambda: hiirs.simulate(duration=float("nan")),
    lambda: hiirs.simulate(input="sine", frequency=-1.0),
    lambda: hiirs.simulate_designs({}, seeds=[]),
    lambda: hiirs.simulate_designs({}, seeds=[-1]),
    lambda: hiirs.sensitivity(method="sobol", trajectories=10),
    lambda: hiirs.sensitivity(parameters=["vehicle.sprung_mass"]),
    lambda: hiirs.optimize(objective="comfort"),
    lambda: hiirs.pareto(bounds={"hiirs.cylinder_bore": (0.0, 0.0)}),
    lambda: hiirs.evaluate({"road.class": 3.0}),
    lambda: hiirs.evaluate({"hiirs.cylinder_bore": 1e308}),
    lambda: hiirs.evaluate(config={"hiirs.cylinder_bore": "wide"}),
    lambda: hiirs.evaluate(config="/no/such/file.toml"),
    lambda: hiirs.hypervolume([[1.0, 2.0]]),
])
def test_odd_input_raises_an_ordinary_exception(call):
    # A panic would surface as pyo3's PanicException, a BaseException that this does not catch.
    with pytest.raises((ValueError, TypeError, OverflowError, hiirs.NumericalError)):
        call()
