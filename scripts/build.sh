#!/usr/bin/env bash
# Configures and builds everything into build/ (Release, 2 jobs).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# Debian's cmake, not whichever one a Python environment put first on PATH.
cmake_bin=$(command -v /usr/bin/cmake || command -v cmake)
"$cmake_bin" -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release > "$root/build.log" 2>&1 || { cat "$root/build.log"; exit 1; }
"$cmake_bin" --build "$root/build" -j2 >> "$root/build.log" 2>&1 || { tail -n 60 "$root/build.log"; exit 1; }
echo "build: ok (log in build.log)"
