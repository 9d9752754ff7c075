"""hiirs.calibrate: the same fit as ``hiirs calibrate`` on the paper's published indices."""

import json
import os
import pathlib
import subprocess
import tomllib

import pytest

import hiirs

ROOT = pathlib.Path(__file__).resolve().parents[3]
TARGETS = ROOT / "examples" / "paper-targets.toml"


def binary():
    """The release binary beside the package's own build (cargo's target directory)."""
    target = os.environ.get("CARGO_TARGET_DIR", ROOT / "target")
    path = pathlib.Path(target) / "release" / "hiirs"
    if not path.exists():
        subprocess.run(["cargo", "build", "--release", "--quiet", "-p", "hiirs"], cwd=ROOT, check=True)
    return path


def test_calibrate_equals_the_command():
    ours = hiirs.calibrate(TARGETS, generations=2)
    out = subprocess.run(
        [str(binary()), "calibrate", "--targets", str(TARGETS), "--generations", "2", "--json", "--quiet"],
        capture_output=True, text=True, check=True,
    )
    theirs = json.loads(out.stdout)
    for p, q in zip(ours["parameters"], theirs["parameters"], strict=True):
        assert p["key"] == q["key"]
        assert p["value"] == pytest.approx(q["value"], rel=1e-12)
    assert ours["cost"] == pytest.approx(theirs["cost"], rel=1e-12)
    assert ours["cost"] <= ours["start_cost"]


def test_the_ready_config_holds_the_fitted_values():
    r = hiirs.calibrate(TARGETS, generations=2)
    config = tomllib.loads(r["config_toml"])
    for p in r["parameters"]:
        section, name = p["key"].split(".", 1)
        assert config[section][name] == pytest.approx(p["value"], rel=1e-12)
        assert p["lower"] <= p["value"] <= p["upper"]


def test_bad_targets_name_the_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[[case]]\nmeasured = { ride_comfrt = 1.0 }\n")
    with pytest.raises(ValueError, match="bad.toml"):
        hiirs.calibrate(bad, generations=1)
    with pytest.raises(ValueError, match="missing.toml"):
        hiirs.calibrate(tmp_path / "missing.toml")
