"""hiirs.cornering: the roll gradient, the step steer and the sine steer (docs/model.md §11),
the same numbers as ``hiirs evaluate --input cornering``."""

import math

import numpy as np
import pytest

import hiirs

FIGURES = [
    "roll_gradient", "steady_roll", "peak_roll", "overshoot", "settling_time",
    "peak_roll_rate", "peak_load_transfer", "load_transfer_ratio", "sine_peak_gain",
    "sine_peak_frequency",
]

G = 9.80665


def test_figures_and_records_agree():
    c = hiirs.cornering(suspension="ts")
    for key in FIGURES:
        assert isinstance(c[key], float) and math.isfinite(c[key]), key
    # The step's record: the steady roll is the roll gradient times the 4 m/s² step.
    assert abs(c["steady_roll"] / (c["roll_gradient"] * 4.0 / G) - 1) < 1e-6
    assert c["roll"].shape == c["time"].shape == c["roll_rate"].shape
    assert abs(c["roll"].max() - c["peak_roll"]) < 1e-12
    assert abs(np.abs(c["roll_rate"]).max() - c["peak_roll_rate"]) < 1e-12
    assert c["time"][1] - c["time"][0] == pytest.approx(1e-3)
    assert c["sine_gain"].max() <= c["sine_peak_gain"]
    assert c["sine_frequency"][0] == pytest.approx(0.1)


def test_a_stiffer_bar_rolls_less_and_the_roll_gradient_is_an_index():
    soft = hiirs.cornering({"anti_roll_bar.stiffness": 1e4}, suspension="arb")
    stiff = hiirs.cornering({"anti_roll_bar.stiffness": 5e4}, suspension="arb")
    assert stiff["roll_gradient"] < soft["roll_gradient"]
    road = hiirs.evaluate({"anti_roll_bar.stiffness": 5e4}, suspension="arb")
    assert road["roll_gradient"] == stiff["roll_gradient"]


def test_bad_input_names_the_key():
    with pytest.raises(ValueError, match="vehicle.cg_height_above_roll_axis"):
        hiirs.cornering({"vehicle.cg_height_above_roll_axis": 20.0}, suspension="ts")
    with pytest.raises(ValueError, match="cornering.rise_time"):
        hiirs.cornering({"cornering.rise_time": 9.0})
