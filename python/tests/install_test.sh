#!/usr/bin/env bash
# The built module installs with pip into a fresh virtual environment, offline
# (Debian's setuptools and wheel; nothing from PyPI), and imports and steps
# there without PYTHONPATH. Usage: install_test.sh <build>/python <scratch dir> <scenario>
set -euo pipefail
built="$1" scratch="$2" scenario="$3"
rm -rf "$scratch"
mkdir -p "$scratch"
# A copy: pip builds in the tree it is given, and the build tree stays as it was.
cp -r "$built" "$scratch/src"
/usr/bin/python3 -m venv --system-site-packages "$scratch/venv"
"$scratch/venv/bin/pip" install --quiet --no-build-isolation --no-index --no-deps "$scratch/src" >"$scratch/pip.log" 2>&1 ||
  { echo "FAILED: pip install"; cat "$scratch/pip.log"; exit 1; }
cd "$scratch"
env -u PYTHONPATH "$scratch/venv/bin/python" - "$scenario" <<'PY'
import sys, swarm_dds
assert "site-packages" in swarm_dds.__file__, swarm_dds.__file__
env = swarm_dds.parallel_env(sys.argv[1], seed=1)
observations, _ = env.reset()
env.step({a: 0 for a in env.agents})
print("installed:", swarm_dds.__file__)
PY
