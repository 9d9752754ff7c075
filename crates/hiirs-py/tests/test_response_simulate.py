"""Spectra and nonlinear runs: shapes, physical bounds, and agreement between paths."""

import numpy as np
import pytest

import hiirs
from conftest import close


def test_response_grid_and_weighting():
    r = hiirs.response(points=64)
    f = r["frequency"]
    assert f.shape == (64,) and np.all(np.diff(np.log(f)) > 0)
    assert np.allclose(np.diff(np.log(f)), np.log(f[1] / f[0]), rtol=1e-9)  # log-spaced
    assert r["magnitude"].shape == (4, 2, 64)
    for name in ["bounce_acceleration", "roll_acceleration", "tire_load_left", "motor_flow_left"]:
        assert np.all(r[name] >= 0), name
    # The comfort weightings never exceed 1: weighted PSDs lie below the raw ones.
    assert np.all(r["bounce_acceleration_weighted"] <= r["bounce_acceleration"] * (1 + 1e-12))
    assert np.all(r["roll_acceleration_weighted"] <= r["roll_acceleration"] * (1 + 1e-12))
    # A symmetric car: the left and right tire loads have the same PSD.
    assert close(r["tire_load_left"], r["tire_load_right"], 1e-9)


def test_ts_has_no_motor_flow():
    r = hiirs.response(suspension="ts", points=16)
    assert np.all(r["motor_flow_left"] == 0)


def test_simulate_record_and_energy():
    s = hiirs.simulate(duration=2.0)
    rec = s["record"]
    n = rec["time"].shape[0]
    assert n > 100
    assert rec["road"].shape == (2, n) and rec["chamber_pressure"].shape == (4, n)
    assert rec["time"][-1] - rec["time"][0] == pytest.approx(2.0, abs=2 * s["dt"])
    assert s["indices"]["harvested_power"] > 0
    # The road's work is dissipated, harvested or stored: the balance closes.
    assert abs(s["energy"]["relative_residual"]) < 0.05


def test_simulate_says_how_far_its_record_reads_the_car():
    # A nearly undamped body bounce: a minute's road lines miss its peak, four minutes do not.
    loose = hiirs.simulate({"traditional.damping": 30.0}, suspension="ts", duration=60.0)
    r = loose["record_resolution"]
    assert r["period"] == 60.0 and r["bounce_acceleration"] < -0.2
    assert r["resolving_period"] == 240.0
    damped = hiirs.simulate(suspension="ts", duration=60.0)["record_resolution"]
    assert abs(damped["ride_comfort"]) < 0.02 and damped["resolving_period"] is None
    assert "record_resolution" not in hiirs.simulate(input="sine", duration=1.0)


def test_simulate_designs_equals_simulate_per_seed():
    # One design, one seed: the batch path and the single run agree to the last bit.
    many = hiirs.simulate_designs({"hiirs.cylinder_bore": [0.04]}, seeds=[5], duration=2.0)
    one = hiirs.simulate({"hiirs.cylinder_bore": 0.04}, seed=5, duration=2.0)
    for key, value in one["indices"].items():
        assert close(many[key][0], value), key


def test_simulate_designs_mean_over_seeds():
    both = hiirs.simulate_designs({}, seeds=[3, 4], duration=2.0)
    a = hiirs.simulate_designs({}, seeds=[3], duration=2.0)
    b = hiirs.simulate_designs({}, seeds=[4], duration=2.0)
    assert both["ride_comfort"] == pytest.approx(0.5 * (a["ride_comfort"] + b["ride_comfort"]), rel=1e-14)
    assert a["ride_comfort"] != b["ride_comfort"]


def test_simulate_cornering_step_steer_and_roll_gradients():
    # Table 1's TS car: the steady roll is the hand formula θ/a_y = M h / (K_φ − M g h),
    # K_φ = 2 b² k_s k_t / (k_s + k_t) (docs/model.md §11), and both gradients equal it.
    g = 9.80665
    k_phi = 2 * 0.825**2 * 112e3 * 1200e3 / (112e3 + 1200e3)
    mh = 1400 * 0.45
    per_g = np.degrees(mh * g / (k_phi - mh * g))
    s = hiirs.simulate(suspension="ts", input="cornering")
    c = s["cornering"]
    assert c["settled"]
    assert c["steady_roll"] == pytest.approx(per_g * 4.0 / g, rel=1e-3)
    assert c["roll_gradient_0_3g"] == pytest.approx(per_g, rel=1e-3)
    assert c["roll_gradient_0_6g"] == pytest.approx(per_g, rel=1e-3)
    assert c["peak_roll"] > c["steady_roll"] and c["overshoot"] > 0
    rec = s["record"]
    n = rec["time"].shape[0]
    assert rec["lateral_acceleration"].shape == (n,) and rec["load_transfer"].shape == (n,)
    assert rec["lateral_acceleration"][-1] == pytest.approx(4.0)
    assert np.degrees(rec["roll"][-1]) == pytest.approx(c["steady_roll"], rel=1e-4)
    # The HIIRS reports whether each gradient settled, with its figure.
    h = hiirs.simulate(input="cornering", duration=2.0)["cornering"]
    assert [r["level"] for r in h["roll_gradients"]] == [0.3, 0.6]
    for r, key in zip(h["roll_gradients"], ["roll_gradient_0_3g", "roll_gradient_0_6g"]):
        assert (h[key] is None) == (not r["settled"])
        assert 0 < r["gradient"] < 1.1 * per_g


def test_simulate_cornering_bad_values_name_the_key():
    with pytest.raises(ValueError, match=r"cornering\.rise_time"):
        hiirs.simulate(input="cornering", design={"cornering.rise_time": 10.0})
    with pytest.raises(ValueError, match=r"cornering\.lateral_acceleration"):
        hiirs.simulate(input="cornering", design={"cornering.lateral_acceleration": -1.0})
