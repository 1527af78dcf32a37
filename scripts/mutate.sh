#!/usr/bin/env bash
# Mutation check of the core's tests: applies each named mutation below to a
# scratch copy of this checkout, one at a time, rebuilds it, runs the native
# tests (dgpc_tests) and the CLI test, and prints `caught` or `survived`.
# Exits 1 if any mutation survived, 2 if the unmutated copy fails or a
# mutation's text is no longer in the core (then update the list below).
# Not part of CI (it takes minutes); run it before and after changing the core.
#
#   bash scripts/mutate.sh            # every mutation
#   bash scripts/mutate.sh NAME...    # only these
#
# The real tree is never modified: the copy (tracked and untracked files, not
# ignored ones) lives in a temporary folder with its own build folder.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cmake_bin=$(command -v /usr/bin/cmake || command -v cmake)

# === The mutations: name, file, exact text, replacement. Each text must occur
# exactly once in its file.
names=() files=() olds=() news=()
mutation() { names+=("$1"); files+=("$2"); olds+=("$3"); news+=("$4"); }

mutation arc-direction-flip native/src/geodesic_polar.cpp \
  'const double expected = -sigma;' \
  'const double expected = sigma;'
mutation no-angle-scaling native/src/local_map.cpp \
  'scale = kTwoPi / angle_sum;' \
  'scale = 1.0;'
mutation boundary-as-interior native/src/local_map.cpp \
  'closed = !mesh.node_is_boundary(node);' \
  'closed = true;'
mutation no-excess-boundary-scaling native/src/local_map.cpp \
  '(closed || angle_sum > kTwoPi)' \
  '(closed)'
mutation no-boundary-gap-ray native/src/local_map.cpp \
  $'if (!closed) {\n      const dvec3 a = mesh.internal_position(mesh.corner_vertex(sectors[m - 1].last)) - s;' \
  $'if (false) {\n      const dvec3 a = mesh.internal_position(mesh.corner_vertex(sectors[m - 1].last)) - s;'
mutation eps-1e-3 native/include/dgpc/geodesic_polar.h \
  'double eps = 1e-12;' \
  'double eps = 1e-3;'
mutation eps-1e-9 native/include/dgpc/geodesic_polar.h \
  'double eps = 1e-12;' \
  'double eps = 1e-9;'
mutation no-same-parent-refresh native/src/geodesic_polar.cpp \
  'auto same_parents = [&](int pa, int pb) { return ni.parent_a == pa && ni.parent_b == pb; };' \
  'auto same_parents = [&](int, int) { return false; };'
mutation edge-seeds-in-face-plane native/src/local_map.cpp \
  'glm::length(d - t * (pb - pa))' \
  'std::hypot(x, y)'

selected=("$@")
wanted() {
  [ ${#selected[@]} -eq 0 ] && return 0
  local s
  for s in "${selected[@]}"; do [ "$s" = "$1" ] && return 0; done
  return 1
}
for s in "${selected[@]}"; do
  printf '%s\n' "${names[@]}" | grep -qxF -- "$s" || { echo "mutate.sh: no mutation named '$s'" >&2; exit 2; }
done

# === A scratch copy with its own build folder (native tests and CLI only).
scratch=$(mktemp -d "${TMPDIR:-/tmp}/dgpc-mutate.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
(cd "$root" && git ls-files -z --cached --others --exclude-standard |
  tar --null -T - --ignore-failed-read -cf - 2> /dev/null) | tar -xf - -C "$scratch/"
mkdir -p "$scratch/build"
log="$scratch/build/mutate.log"
"$cmake_bin" -S "$scratch" -B "$scratch/build" -DCMAKE_BUILD_TYPE=Release -DDGPC_BUILD_PYTHON=OFF \
  -DDGPC_BUILD_BENCH=OFF -DDGPC_MESH_DIR="$root/.cache/meshes" > "$log" 2>&1 || { cat "$log"; exit 2; }

build() { "$cmake_bin" --build "$scratch/build" -j2 --target dgpc_tests dgpc_cli >> "$log" 2>&1; }
# Prints the number of failing tests (native tests plus the CLI script as one).
failing() {
  local n
  n=$(DGPC_REQUIRE_FIXTURES=1 "$scratch/build/tests/dgpc_tests" --gtest_brief=1 2>&1 |
      grep '^\[  FAILED  \] [A-Za-z]' | sed 's/ (.*//' | sort -u | wc -l || true)
  bash "$scratch/tests/cli/cli_test.sh" "$scratch/build/bin/dgpc" > /dev/null 2>&1 || n=$((n + 1))
  echo "$n"
}

echo "mutate.sh: building the unmutated copy in $scratch"
build || { tail -n 40 "$log"; exit 2; }
base=$(failing)
if [ "$base" -ne 0 ]; then
  echo "mutate.sh: the unmutated copy fails $base tests; fix those first" >&2
  exit 2
fi

survivors=0
for i in "${!names[@]}"; do
  name=${names[$i]} file="$scratch/${files[$i]}"
  wanted "$name" || continue
  cp "$file" "$file.orig"
  if ! python3 - "$file" "${olds[$i]}" "${news[$i]}" <<'EOF'
import sys
path, old, new = sys.argv[1:4]
text = open(path).read()
count = text.count(old)
if count != 1:
    sys.exit(f"mutate.sh: {path}: the text of this mutation occurs {count} times (expected once):\n{old}")
open(path, "w").write(text.replace(old, new))
EOF
  then
    echo "mutate.sh: mutation '$name' no longer applies; update scripts/mutate.sh" >&2
    exit 2
  fi
  if ! build; then
    tail -n 40 "$log"
    echo "mutate.sh: mutation '$name' does not build" >&2
    exit 2
  fi
  n=$(failing)
  if [ "$n" -gt 0 ]; then
    printf 'caught    %-28s (%d failing)\n' "$name" "$n"
  else
    printf 'survived  %s\n' "$name"
    survivors=$((survivors + 1))
  fi
  mv "$file.orig" "$file"
  touch "$file"
done

if [ "$survivors" -gt 0 ]; then
  echo "mutate.sh: $survivors mutations survived" >&2
  exit 1
fi
echo "mutate.sh: every mutation was caught"
