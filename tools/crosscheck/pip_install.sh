#!/usr/bin/env bash
# Installs Python packages from PyPI into the Python that `python3` runs (the user's Python, not
# a virtual environment of this project); shared by install.sh and install_vision.sh.
# Usage: pip_install.sh MODULE[,MODULE…] REQUIREMENT…   e.g. pip_install.sh mujoco,numpy "mujoco>=3.2" numpy
# Idempotent: nothing happens when every MODULE imports already. Set PYTHON to use another interpreter.
set -euo pipefail

modules="$1"
shift
PYTHON="${PYTHON:-python3}"
if ! command -v "$PYTHON" >/dev/null 2>&1; then
    echo "$(basename "$0"): $PYTHON not found; install Python 3 first" >&2
    exit 1
fi
report="import importlib; print(', '.join(f'{m} {importlib.import_module(m).__version__}' for m in '$modules'.split(',')))"
if "$PYTHON" -c "import $modules" >/dev/null 2>&1; then
    echo "already installed: $("$PYTHON" -c "$report")"
    exit 0
fi
prefix="$("$PYTHON" -c 'import sys; print(sys.prefix)')"
echo "installing $* from PyPI into the Python at $prefix ($PYTHON -m pip install)"
if ! "$PYTHON" -m pip install --upgrade-strategy only-if-needed "$@"; then
    # A system Python that refuses global installs (PEP 668): install for this user instead.
    "$PYTHON" -m pip install --user --upgrade-strategy only-if-needed "$@"
fi
echo "installed: $("$PYTHON" -c "$report")"
