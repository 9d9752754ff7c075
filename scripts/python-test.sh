#!/usr/bin/env bash
# The Python package's tests on a fresh machine (network to PyPI only): a venv with maturin,
# pytest and the libraries the adapters fit (numpy, pandas, pymoo, SALib, dask.distributed),
# FMPy (the FMI importer that checks the FMUs), then `pip install crates/hiirs-py` (maturin
# builds the extension with cargo) and the FMU binary (`cargo build -p hiirs-fmu`, named to the
# tests by HIIRS_FMU_BINARY), then pytest.
#
#   scripts/python-test.sh            # venv in target/python-venv (reused when present)
#   HIIRS_VENV=/tmp/v scripts/python-test.sh -k evaluate    # other venv; pytest arguments
set -euo pipefail
cd "$(dirname "$0")/.."

venv=${HIIRS_VENV:-target/python-venv}
python=${PYTHON:-python3}

if ! [ -x "$venv/bin/python" ]; then
  echo "== venv $venv"
  "$python" -m venv "$venv"
fi
venv=$(cd "$venv" && pwd)
echo "== pip install the test tools"
"$venv/bin/python" -m pip install --quiet --upgrade pip
"$venv/bin/python" -m pip install --quiet maturin pytest numpy pandas pymoo SALib "dask[distributed]" "fmpy>=0.3,<0.4"

echo "== pip install crates/hiirs-py"
"$venv/bin/python" -m pip install --quiet --force-reinstall --no-deps crates/hiirs-py

echo "== cargo build the FMU binary (hiirs-fmu)"
cargo build --release --locked -p hiirs-fmu --lib
export HIIRS_FMU_BINARY=${HIIRS_FMU_BINARY:-$PWD/target/release/libhiirs_fmu.so}

echo "== pytest crates/hiirs-py/tests"
# Run from the tests directory so that `import hiirs` is the installed package.
cd crates/hiirs-py/tests
exec "$venv/bin/python" -m pytest -q -p no:cacheprovider "$@" .
