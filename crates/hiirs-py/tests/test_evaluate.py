"""hiirs.evaluate and the config helpers: the same numbers as the study's other paths."""

import numpy as np
import pytest

import hiirs
from conftest import close

FIELDS = [
    "ride_comfort", "road_holding", "road_holding_right", "harvested_power",
    "harvested_power_separate", "bounce_acceleration", "roll_acceleration",
    "bounce_acceleration_unweighted", "roll_acceleration_unweighted", "motor_flow_rms",
    "motor_flow_correlation", "strut_dissipated_power", "chamber_pressure_rms", "pressure_margin",
    "roll_gradient",
]


def test_config_keys_and_defaults_agree():
    keys = hiirs.config_keys()
    defaults = hiirs.default_config()
    assert len(keys) > 20
    for info in keys:
        assert info.unit and info.meaning
        if info.key in defaults:
            assert defaults[info.key] == info.default
    assert defaults["hiirs.cylinder_bore"] > 0


def test_every_index_of_the_json_is_returned():
    result = hiirs.evaluate()
    assert sorted(result) == sorted(FIELDS)
    fields = hiirs.index_fields()
    assert [f.key for f in fields] == FIELDS == list(result)
    assert all(f.unit and f.meaning for f in fields)
    assert hiirs.PAPER_OBJECTIVES == ("ride_comfort", "road_holding", "harvested_power")
    assert result["motor_flow_rms"].shape == (2,)
    assert isinstance(result["ride_comfort"], float)


def test_batch_rows_equal_single_designs(designs):
    batch = hiirs.evaluate(designs)
    assert batch["ride_comfort"].shape == (12,)
    for row in range(12):
        single = hiirs.evaluate({k: float(v[row]) for k, v in designs.items()})
        for field in FIELDS:
            assert close(batch[field][row], single[field]), field


def test_dataframe_equals_dict(designs):
    pd = pytest.importorskip("pandas")
    frame = pd.DataFrame(designs)
    a, b = hiirs.evaluate(frame), hiirs.evaluate(designs)
    for field in FIELDS:
        assert np.array_equal(a[field], b[field])


def test_dataframe_text_column_applies_to_every_row(designs):
    pd = pytest.importorskip("pandas")
    frame = pd.DataFrame(designs)
    frame["road.class"] = "D"
    a = hiirs.evaluate(frame)
    b = hiirs.evaluate({**designs, "road.class": "D"})
    assert np.array_equal(a["ride_comfort"], b["ride_comfort"])
    frame.loc[0, "road.class"] = "C"
    with pytest.raises(ValueError, match="road.class: a text value must be the same"):
        hiirs.evaluate(frame)


def test_scalars_are_shared_by_every_row(designs):
    bore = designs.pop("hiirs.cylinder_bore")
    shared = hiirs.evaluate({**designs, "hiirs.cylinder_bore": 0.04})
    explicit = hiirs.evaluate({**designs, "hiirs.cylinder_bore": np.full(12, 0.04)})
    assert np.array_equal(shared["ride_comfort"], explicit["ride_comfort"])
    assert not np.array_equal(bore, np.full(12, 0.04))


def test_equals_the_optimisers_view_of_the_initial_design():
    # optimize() evaluates the base design through the design problem of the GA and
    # returns it through the study's JSON serialisation: another path, the same numbers.
    report = hiirs.optimize(population=4, generations=1)
    direct = hiirs.evaluate(report["initial"]["design"])
    for field in FIELDS:
        assert close(direct[field], report["initial"]["indices"][field]), field


def test_equals_the_pareto_front():
    report = hiirs.pareto(population=16, generations=3)
    front = report["front"]
    design = {k: front[k] for k in hiirs.PAPER_VARIABLES}
    again = hiirs.evaluate(design)
    for field in FIELDS:
        assert close(again[field], front[field]), field


def test_rougher_road_scales_the_linear_indices():
    # A linear model on a road PSD scaled by 4 (ISO 8608 class D vs C, same waviness):
    # RMS indices double and the harvested power (a mean square) quadruples.
    c = hiirs.evaluate({"road.class": "C"})
    d = hiirs.evaluate({"road.class": "D"})
    assert d["ride_comfort"] == pytest.approx(2 * c["ride_comfort"], rel=1e-9)
    assert d["road_holding"] == pytest.approx(2 * c["road_holding"], rel=1e-9)
    assert d["harvested_power"] == pytest.approx(4 * c["harvested_power"], rel=1e-9)


def test_symmetric_car_and_passive_suspensions():
    ts = hiirs.evaluate(suspension="ts")
    assert ts["harvested_power"] == 0.0
    assert ts["road_holding"] == pytest.approx(ts["road_holding_right"], rel=1e-12)
    arb = hiirs.evaluate({"anti_roll_bar.stiffness": [1e4, 5e4]}, suspension="arb")
    # A stiffer bar resists roll: less roll acceleration is not guaranteed, but the two
    # designs must differ.
    assert arb["roll_acceleration"][0] != arb["roll_acceleration"][1]


def test_config_dict_equals_design_values():
    a = hiirs.evaluate({"hiirs.cylinder_bore": 0.03})
    b = hiirs.evaluate(config={"hiirs.cylinder_bore": 0.03})
    for field in FIELDS:
        assert np.array_equal(a[field], b[field]), field


def test_config_from_a_toml_file(tmp_path):
    path = tmp_path / "car.toml"
    path.write_text("[hiirs]\ncylinder_bore = 0.03\n")
    a = hiirs.evaluate(config=path)
    b = hiirs.evaluate({"hiirs.cylinder_bore": 0.03})
    assert a["ride_comfort"] == b["ride_comfort"]


def test_values_equal_the_command_json():
    # The same design through `hiirs evaluate --json` (the binary) and hiirs.evaluate.
    import json
    import subprocess
    from test_calibrate import binary

    args = ["evaluate", "--suspension", "hiirs", "--json", "--set", "hiirs.cylinder_bore=0.042"]
    cli = json.loads(subprocess.run([str(binary()), *args], capture_output=True, text=True, check=True).stdout)
    ours = hiirs.evaluate({"hiirs.cylinder_bore": 0.042})
    for field in FIELDS:
        assert close(ours[field], cli[field]), field


def test_front_equals_the_command_json():
    import json
    import subprocess
    from test_calibrate import binary

    args = ["pareto", "--population", "12", "--generations", "4", "--json", "--quiet"]
    cli = json.loads(subprocess.run([str(binary()), *args], capture_output=True, text=True, check=True).stdout)
    ours = hiirs.pareto(population=12, generations=4)
    assert ours["hypervolume"] == pytest.approx(cli["hypervolume"], rel=1e-12)
    j1 = sorted(p["indices"]["ride_comfort"] for p in cli["front"])
    assert close(np.sort(np.asarray(ours["front"]["ride_comfort"])), np.asarray(j1))
