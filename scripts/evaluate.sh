#!/usr/bin/env bash
# The evaluation (issue 4), one command: installs what it needs, builds, and runs
# bench/evaluation, which writes docs/evaluation.md and docs/evaluation/*.png
# (the paper's Tables 1-4 and Figures 10-18 for DGPC, ExpMap, geometry-central's
# log map, Adobe Lagrange's DGPC and the exact reference, and local-query timings
# against Lagrange). A few minutes on a 2-core machine. setup.sh installs
# adobe-lagrange into .venv.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup.sh"
bash "$root/scripts/fetch_meshes.sh" > /dev/null
venv="$root/.venv"
# The peer method and the plots, into the project's venv (CPython 3.11, like the module).
if ! "$venv/bin/python" -c "import potpourri3d, matplotlib" > /dev/null 2>&1; then
  echo "evaluate: installing potpourri3d and matplotlib into .venv"
  "$venv/bin/python" -m pip install -q --disable-pip-version-check potpourri3d==1.4.0 matplotlib \
    > "$venv/pip-evaluate.log" 2>&1 || { tail -n 20 "$venv/pip-evaluate.log"; exit 1; }
fi
bash "$root/scripts/build.sh"  # build/python: _dgpc and _dgpc_exact
start=$(date +%s)
PYTHONPATH="$root/build/python:$root/bench" "$venv/bin/python" -m evaluation --root "$root"
# Figure 19 (issue 11): local resampling against 3D smoothing and Blender's Smooth Vertices
# (bpy in .venv), on libcgal-demo meshes; its own section of docs/evaluation.md.
PYTHONPATH="$root/build/python:$root/bench" "$venv/bin/python" -m evaluation.relax_eval --root "$root" > /dev/null
echo "evaluate: done in $(( $(date +%s) - start )) s (build excluded); see docs/evaluation.md"
