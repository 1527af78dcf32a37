#!/usr/bin/env bash
# Builds the installable packages into build/:
#   build/dgpc_decal.zip            legacy add-on (Blender 3.x and 4.x: Preferences > Add-ons > Install)
#   build/dgpc_decal_extension.zip  Blender 4.2+ extension: manifest + the native module as a wheel
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
cmake_bin=$(command -v /usr/bin/cmake || command -v cmake)
"$cmake_bin" --build "$root/build" --target addon_zip > /dev/null

# The wheel, with the build tools setup.sh put in .venv (nothing is fetched here).
stage="$root/build/extension/dgpc_decal"
rm -rf "$root/build/extension" && mkdir -p "$stage/wheels"
"$root/.venv/bin/python" -m pip wheel --no-build-isolation --no-deps -q -w "$stage/wheels" "$root" \
  > "$root/build/wheel.log" 2>&1 || { tail -n 30 "$root/build/wheel.log"; exit 1; }
for f in "$root"/addon/dgpc_decal/*.py "$root/addon/dgpc_decal/blender_manifest.toml"; do cp "$f" "$stage/"; done
(cd "$root/build/extension" && rm -f ../dgpc_decal_extension.zip && "$cmake_bin" -E tar cf ../dgpc_decal_extension.zip --format=zip dgpc_decal)
ls -l "$root/build/dgpc_decal.zip" "$root/build/dgpc_decal_extension.zip" "$stage"/wheels/*.whl
