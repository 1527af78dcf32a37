#!/usr/bin/env bash
# Installs what the build and tests need, from Debian's packages, when missing.
# Safe to run repeatedly; installs nothing when everything is present.
set -euo pipefail

packages=(g++ make cmake pkg-config libglm-dev libgtest-dev libtinyobjloader-dev
          python3-dev python3-numpy python3-pytest python3-venv pybind11-dev)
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
