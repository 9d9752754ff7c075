#!/usr/bin/env bash
# Every test of hiirs: Rust (unit, integration, doc), the library examples, the Python
# package (in its own venv), and the browser checks of the report and the explorer.
# Installs what the tests need on a fresh Debian machine (Chromium, a Python venv).
# Usage: scripts/test-all.sh            (from anywhere; run as root for the apt install)
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TERM_COLOR=never
target=$(cargo metadata --format-version 1 --no-deps | python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')

echo "== Rust tests"
cargo test --workspace --release --locked
# The steps below run what `cargo test` built: the binary and the examples, with the
# workspace's features. (`cargo run -p X` or `cargo build -p X` would resolve the features of
# X alone and compile most dependencies and every hiirs crate a second time.)
cargo build --workspace --release --locked --bins --examples

echo "== library examples"
for example in evaluate front calibrate study; do
  "$target/release/examples/$example" > "$target/example-$example.out"
  echo "example $example: $(wc -l < "$target/example-$example.out") lines"
done

echo "== Python package"
bash scripts/python-test.sh

echo "== browser: report and explorer"
if ! [ -x /usr/bin/chromium ] || ! [ -x /usr/bin/chromedriver ]; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver >/dev/null
fi
"$target/release/hiirs" reproduce --quick --quiet --out "$target/test-report"
python3 scripts/check-report.py "$target/test-report" --screenshot "$target/test-report/screenshot.png"
python3 scripts/check-explorer.py --hiirs "$target/release/hiirs" --screenshot "$target/explorer.png"

echo "== the explorer under load (loopback, bounded: 32 clients, 5000 requests)"
"$target/release/examples/load" "$target/release/hiirs" 32 5000
echo "all tests passed"
