#!/usr/bin/env bash
# `pip install .` as a user does it (issue 16), checked: a venv that sees Debian's
# NumPy and pytest (--system-site-packages), Debian's pip and setuptools with no
# build isolation (nothing downloaded), the module built in BUILD_DIR (already
# configured with TUBEWATCH_PYTHON=ON: only the module is built, if anything),
# then `import tubewatch` from elsewhere runs the package's own check.
#   scripts/test-pip-install.sh BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/.."
build=$(realpath "$1")
unset PYTHONPATH  # the installed copy, not build/python
venv="$build/pip-venv"
rm -rf "$venv"
/usr/bin/python3 -m venv --system-site-packages "$venv"
TUBEWATCH_BUILD_DIR="$build" "$venv/bin/pip" install --no-build-isolation --no-deps --no-index -q .
cd /
"$venv/bin/python" - <<'PY'
import numpy as np
import tubewatch as tw
assert tw.__file__.startswith(__import__("sys").prefix), tw.__file__  # the installed copy
r = tw.plan(iterations=300, seed=2)
assert r["success"] and r["path"].shape[1] == 3
f = tw.fly(r["path"], seed=2)
h = tw.monitor(f["log"], model="sim-drone", horizons=(1,))[0]
assert h.scores["comparisons"] > 0 and 0.0 <= h.scores["c_sub"] <= 1.0
print(f"pip install: tubewatch {tw.__version__} from {tw.__file__}: c_sub {h.scores['c_sub']:.3f}")
PY
