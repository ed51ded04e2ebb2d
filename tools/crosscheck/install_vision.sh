#!/usr/bin/env bash
# Installs the Python packages of the vision cross-check (numpy, scipy) from PyPI into the
# Python that `python3` runs (the user's Python, not a virtual environment of this project),
# as install.sh does for the MuJoCo cross-check. Idempotent: nothing happens when both import
# already. Set PYTHON to use another interpreter. CI does not need them: the reference
# responses the tests read are committed in tests/fixtures/vision_scipy/.
set -euo pipefail

PYTHON="${PYTHON:-python3}"
if ! command -v "$PYTHON" >/dev/null 2>&1; then
    echo "install_vision.sh: $PYTHON not found; install Python 3 first" >&2
    exit 1
fi
prefix="$("$PYTHON" -c 'import sys; print(sys.prefix)')"
if "$PYTHON" -c 'import numpy, scipy' >/dev/null 2>&1; then
    "$PYTHON" -c 'import numpy, scipy; print(f"numpy {numpy.__version__} and scipy {scipy.__version__} already installed")'
    exit 0
fi
echo "installing numpy and scipy from PyPI into the Python at $prefix ($PYTHON -m pip install)"
if ! "$PYTHON" -m pip install --upgrade-strategy only-if-needed numpy "scipy>=1.10"; then
    # A system Python that refuses global installs (PEP 668): install for this user instead.
    "$PYTHON" -m pip install --user --upgrade-strategy only-if-needed numpy "scipy>=1.10"
fi
"$PYTHON" -c 'import numpy, scipy; print(f"installed numpy {numpy.__version__}, scipy {scipy.__version__}")'
