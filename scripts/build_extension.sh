#!/usr/bin/env bash
# Builds the installable packages into build/:
#   build/dgpc_decal.zip            legacy add-on (Blender 3.x to 5.x: Preferences > Add-ons > Install)
#   build/dgpc_decal_extension.zip  Blender 4.2+ extension: manifest + the native module as a wheel
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
cmake_bin=$(command -v /usr/bin/cmake || command -v cmake)
"$cmake_bin" --build "$root/build" --target addon_zip > /dev/null

# The wheel, with the build tools setup.sh put in .venv (nothing is fetched here).
# One wheel carries the module for each CPython the build found (3.11, and 3.13
# where .venv313 exists): Blender keeps one wheel per distribution name and looks
# only at its platform tag, so two wheels of one name cannot serve 4.x and 5.x.
tags="cp311-cp311-linux_x86_64"
if [ -x "$root/.venv313/bin/python" ]; then tags="$tags;cp313-cp313-linux_x86_64"; fi
stage="$root/build/extension/dgpc_decal"
rm -rf "$root/build/extension" && mkdir -p "$stage/wheels"
"$root/.venv/bin/python" -m pip wheel --no-build-isolation --no-deps -q -w "$stage/wheels" \
  --config-settings=wheel.tags="$tags" --config-settings=build-dir="$root/build/wheel" "$root" \
  > "$root/build/wheel.log" 2>&1 || { tail -n 30 "$root/build/wheel.log"; exit 1; }
wheel=$(cd "$stage/wheels" && ls dgpc_native-*.whl)
for f in "$root"/addon/dgpc_decal/*.py; do cp "$f" "$stage/"; done
# The manifest names the wheel as built (its tags say which Pythons it serves).
sed "s|^wheels = .*|wheels = [\"./wheels/$wheel\"]|" "$root/addon/dgpc_decal/blender_manifest.toml" \
  > "$stage/blender_manifest.toml"
grep -q "$wheel" "$stage/blender_manifest.toml" || { echo "build_extension: no wheels line in the manifest"; exit 1; }
(cd "$root/build/extension" && rm -f ../dgpc_decal_extension.zip && "$cmake_bin" -E tar cf ../dgpc_decal_extension.zip --format=zip dgpc_decal)
ls -l "$root/build/dgpc_decal.zip" "$root/build/dgpc_decal_extension.zip" "$stage"/wheels/*.whl
