#!/usr/bin/env bash
# Installs what the build and tests need, from Debian's packages, when missing.
# Safe to run repeatedly; installs nothing when everything is present.
set -euo pipefail

packages=(g++ make cmake pkg-config libglm-dev libgtest-dev
          python3-dev python3-numpy python3-pytest python3-venv pybind11-dev blender libcgal-dev
          libx11-6 libxrender1 libxfixes3 libxi6 libxkbcommon0 libsm6 libgl1 libegl1)  # last line: bpy headless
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

# Blender 4.x as a Python module (PyPI's bpy) in the project's venv, on the same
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
