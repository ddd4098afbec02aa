#!/usr/bin/env bash
# Installs the peers into their own virtualenv: tnsgrt (it needs numpy<2, so it
# cannot share tenseg's; used by bench_tower.py) and MuJoCo (PyPI `mujoco`, the
# peer of bench_dynamics.py: it runs benchmarks/peer_mujoco.py in this venv).
set -euo pipefail
cd "$(dirname "$0")/.."
test -x .venv-tnsgrt/bin/python || python3 -m venv .venv-tnsgrt
.venv-tnsgrt/bin/pip install --quiet "numpy<2" "pandas==2.2.*" cvxpy tnsgrt
.venv-tnsgrt/bin/pip install --quiet "mujoco>=3.2"
