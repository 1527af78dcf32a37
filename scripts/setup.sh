#!/usr/bin/env bash
# Installs what the build and tests need, from Debian's packages, when missing.
# Safe to run repeatedly; installs nothing when everything is present.
set -euo pipefail

packages=(g++ make cmake pkg-config libglm-dev libgtest-dev
          python3-dev python3-numpy python3-pytest python3-venv pybind11-dev blender libcgal-dev libcgal-demo
          libx11-6 libxrender1 libxfixes3 libxi6 libxkbcommon0 libsm6 libgl1 libegl1  # bpy headless
          xvfb xauth libgl1-mesa-dri)  # the GUI test: Blender 3.4 under Xvfb with Mesa's software OpenGL
packages+=(clang-14 libclang-rt-14-dev llvm-14)  # scripts/sanitize.sh: ASan, UBSan, libFuzzer, llvm-symbolizer
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  if [ "$(id -u)" -eq 0 ]; then sudo=(); else sudo=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -q
  "${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# Blender 4.5 LTS as a Python module (PyPI's bpy) in the project's venv, on the same
# CPython 3.11 as Debian's Blender, so that one build of the native module serves both.
root=$(cd "$(dirname "$0")/.." && pwd)
bpy_version=4.5.15
venv="$root/.venv"
if ! "$venv/bin/python" -c "import bpy, pytest, scikit_build_core, pybind11, potpourri3d, sys; sys.exit(bpy.app.version_string.split()[0] != '$bpy_version')" \
    > /dev/null 2>&1; then
  echo "setup: installing bpy==$bpy_version into .venv"
  /usr/bin/python3.11 -m venv "$venv"
  "$venv/bin/python" -m pip install -q --disable-pip-version-check "bpy==$bpy_version" pytest \
    scikit-build-core pybind11 potpourri3d==1.4.0 \
    > "$root/.venv/pip.log" 2>&1 || { tail -n 20 "$root/.venv/pip.log"; exit 1; }
fi

# Blender 5.x as a Python module (PyPI's bpy 5.2 LTS) runs CPython 3.13, which is not
# a Debian 12 package: use a CPython 3.13 under pyenv (its real interpreter; pyenv's
# python3.13 shim refuses to run) for a second venv, .venv313. An existing .venv313
# (also a symlink to a shared one) that has everything is used as it is.
bpy5_version=5.2.4
venv313="$root/.venv313"
find_python313() {
  local candidates=() p prefix
  if command -v pyenv > /dev/null 2>&1; then
    for v in 3.13 $(pyenv versions --bare 2> /dev/null | grep -E '^3\.13(\.|$)' | sort -Vr); do
      prefix=$(pyenv prefix "$v" 2> /dev/null) && candidates+=("$prefix/bin/python3.13")
    done
  fi
  for p in $(ls -d "${PYENV_ROOT:-$HOME/.pyenv}"/versions/3.13* 2> /dev/null | sort -Vr); do
    candidates+=("$p/bin/python3.13")
  done
  candidates+=(/usr/bin/python3.13 /usr/local/bin/python3.13)
  for p in "${candidates[@]}"; do
    # The real interpreter, not a shim: it must run and be 3.13.
    if [ -x "$p" ] && "$p" -c 'import sys, venv; sys.exit(sys.version_info[:2] != (3, 13))' > /dev/null 2>&1; then
      echo "$p"; return 0
    fi
  done
  return 1
}
if "$venv313/bin/python" -c "import bpy, pytest, numpy, scikit_build_core, pybind11, sys; sys.exit(bpy.app.version_string.split()[0] != '$bpy5_version')" \
    > /dev/null 2>&1; then
  :  # ready
elif python313=$(find_python313); then
  echo "setup: installing bpy==$bpy5_version into .venv313 (CPython 3.13: $python313)"
  "$python313" -m venv "$venv313"
  "$venv313/bin/python" -m pip install -q --disable-pip-version-check "bpy==$bpy5_version" pytest numpy \
    scikit-build-core pybind11 > "$venv313/pip.log" 2>&1 || { tail -n 20 "$venv313/pip.log"; exit 1; }
else
  echo "setup: no CPython 3.13 found (pyenv prefix 3.13, \$PYENV_ROOT/versions/3.13*, python3.13): no .venv313; the Blender 5.x tests will report as skipped"
fi

# Adobe Lagrange's DGPC, the measured peer of scripts/evaluate.sh and tests/python/test_evaluation.py.
lagrange_version=6.49.0
if ! "$venv/bin/python" -c "import lagrange.geodesic, importlib.metadata as m, sys; sys.exit(m.version('adobe-lagrange') != '$lagrange_version')" \
    > /dev/null 2>&1; then
  echo "setup: installing adobe-lagrange==$lagrange_version into .venv"
  "$venv/bin/python" -m pip install -q --disable-pip-version-check "adobe-lagrange==$lagrange_version" \
    > "$root/.venv/pip-lagrange.log" 2>&1 || { tail -n 20 "$root/.venv/pip-lagrange.log"; exit 1; }
fi
