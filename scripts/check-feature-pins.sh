#!/usr/bin/env bash
# Checks the feature pins of crates/hiirs-py/Cargo.toml: every unit that maturin's build of the
# Python package compiles (`cargo rustc` on hiirs-py alone) must be one the workspace build of
# .ci/run compiles, with the same features and profile, so that the wheel build reuses it
# (hiirs-py itself and pyo3 included: the wheel build then compiles nothing, given .ci/run's
# PYO3_PYTHON). Compares cargo's unit graphs; builds nothing (a few seconds).
# On failure it names each differing unit: enable the missing features in hiirs-py's pins.
#   scripts/check-feature-pins.sh
set -euo pipefail
cd "$(dirname "$0")/.."
# `--unit-graph` is unstable: allowed on a stable toolchain with RUSTC_BOOTSTRAP=1.
export RUSTC_BOOTSTRAP=1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cargo build --release --workspace --locked --lib --bins --tests --examples \
    --unit-graph -Z unstable-options > "$tmp/workspace.json"
# As maturin runs it (`[tool.maturin]` of crates/hiirs-py/pyproject.toml: release, extension-module).
cargo rustc --lib --profile release --features extension-module --crate-type cdylib --locked \
    --manifest-path crates/hiirs-py/Cargo.toml --unit-graph -Z unstable-options > "$tmp/wheel.json"
python3 - "$tmp/workspace.json" "$tmp/wheel.json" <<'PY'
import json, sys

def units(path):
    graph = json.load(open(path))
    return {
        (u["pkg_id"], u["target"]["name"], u["mode"], tuple(u["features"]),
         json.dumps(u["profile"], sort_keys=True))
        for u in graph["units"]
    }

workspace, wheel = units(sys.argv[1]), units(sys.argv[2])
missing = sorted(u for u in wheel - workspace if not u[0].startswith("path+"))
for pkg, target, mode, features, _ in missing:
    have = sorted(set(u[3] for u in workspace if u[0] == pkg and u[1] == target and u[2] == mode))
    print(f"{pkg} ({target}, {mode}): wheel build {list(features)}, workspace {[list(f) for f in have]}")
local = sorted(u[0] for u in wheel - workspace if u[0].startswith("path+"))
for pkg in local:
    print(f"{pkg}: the wheel build resolves other features or profile than the workspace build")
if missing or local:
    print(f"check-feature-pins: {len(missing) + len(local)} unit(s) of the wheel build differ from "
          "the workspace build's; pin their features in crates/hiirs-py/Cargo.toml", file=sys.stderr)
    sys.exit(1)
print(f"check-feature-pins: all {len(wheel)} units of the wheel build are the workspace build's")
PY
