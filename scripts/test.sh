#!/usr/bin/env bash
# The project's test command: installs what is missing, builds, runs every test.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/setup.sh"
bash "$root/scripts/fetch_meshes.sh" > /dev/null
bash "$root/scripts/build.sh"
bash "$root/scripts/build_extension.sh" > /dev/null  # the packages, for the install test
rm -rf "$root/build/extension_user"
ctest_bin=$(command -v /usr/bin/ctest || command -v ctest)
cd "$root/build"
DGPC_REQUIRE_FIXTURES=1 "$ctest_bin" --output-on-failure -j2  # it fetched the meshes and made .venv: nothing may skip
