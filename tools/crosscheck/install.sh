#!/usr/bin/env bash
# Installs the Python packages of the MuJoCo cross-check (mujoco, numpy) from PyPI into the
# Python that `python3` runs (the user's Python, not a virtual environment of this project).
# Idempotent: packages that import already are left alone. Set PYTHON to use another interpreter.
set -euo pipefail

PYTHON="${PYTHON:-python3}"
if ! command -v "$PYTHON" >/dev/null 2>&1; then
    echo "install.sh: $PYTHON not found; install Python 3 first" >&2
    exit 1
fi
prefix="$("$PYTHON" -c 'import sys; print(sys.prefix)')"
if "$PYTHON" -c 'import mujoco, numpy' >/dev/null 2>&1; then
    "$PYTHON" -c 'import mujoco, numpy; print(f"mujoco {mujoco.__version__} and numpy {numpy.__version__} already installed")'
    exit 0
fi
echo "installing mujoco and numpy from PyPI into the Python at $prefix ($PYTHON -m pip install)"
if ! "$PYTHON" -m pip install --upgrade-strategy only-if-needed "mujoco>=3.2" numpy; then
    # A system Python that refuses global installs (PEP 668): install for this user instead.
    "$PYTHON" -m pip install --user --upgrade-strategy only-if-needed "mujoco>=3.2" numpy
fi
"$PYTHON" -c 'import mujoco, numpy; print(f"installed mujoco {mujoco.__version__}, numpy {numpy.__version__}")'
