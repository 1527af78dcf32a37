#!/usr/bin/env bash
# End-to-end checks of the dgpc command-line tool: output format, exact values
# on a planar grid, error exits and defect reports. Usage: cli_test.sh PATH/TO/dgpc
set -u
dgpc=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
passes=0
check() {  # check NAME COMMAND...: the command must succeed
  local name=$1
  shift
  if "$@"; then
    passes=$((passes + 1))
  else
    echo "FAIL: $name" >&2
    failures=$((failures + 1))
  fi
}

# A 6x6 unit triangle grid in z = 0 (OBJ, 1-based, with a vt record to ignore),
# and the same as OFF with a quad in place of two triangles.
{
  for j in 0 1 2 3 4 5 6; do for i in 0 1 2 3 4 5 6; do echo "v $i $j 0"; done; done
  echo "vt 0 0"
  for j in 0 1 2 3 4 5; do for i in 0 1 2 3 4 5; do
    a=$((j * 7 + i + 1)); echo "f $a $((a + 1)) $((a + 8))"; echo "f $a $((a + 8)) $((a + 7))"
  done; done
} > "$tmp/grid.obj"
{
  echo "OFF"; echo "4 1 0"; echo "0 0 0"; echo "1 0 0"; echo "1 1 0"; echo "0 1 0"; echo "4 0 1 2 3"
} > "$tmp/quad.off"

# --- polar from the centre vertex: 49 lines, r = Euclidean distance to 1e-12.
"$dgpc" polar "$tmp/grid.obj" --vertex 24 --repeat 3 > "$tmp/out" 2> "$tmp/err"
check "polar exits 0" test $? -eq 0
check "one line per vertex" test "$(wc -l < "$tmp/out")" -eq 49
check "index<TAB>r<TAB>theta format" awk -F'\t' 'NF != 3 || $1 !~ /^[0-9]+$/ { bad = 1 } END { exit bad }' "$tmp/out"
check "r is Euclidean" awk -F'\t' '{ x = $1 % 7 - 3; y = int($1 / 7) - 3; d = sqrt(x * x + y * y) - $2;
  if (d > 1e-12 || d < -1e-12 || $3 < 0 || $3 >= 6.283185307179586) bad = 1 } END { exit bad }' "$tmp/out"
check "17 significant digits" grep -q $'^32\t1.4142135623730951\t' "$tmp/out"
check "stats line last" grep -Eq '^reached=49 popped=[0-9]+ step_ratio=[0-9.]+ ms=[0-9.]+$' <(tail -n 1 "$tmp/err")

# --- edge and face sources, radius, direction, OFF polygons.
"$dgpc" polar "$tmp/grid.obj" --edge 24 25 0.5 --radius 1.2 > "$tmp/out" 2> "$tmp/err"
check "edge source within radius" awk -F'\t' '$2 > 3 { bad = 1 } END { exit bad || NR == 0 || NR >= 49 }' "$tmp/out"
"$dgpc" polar "$tmp/grid.obj" --face 0 0.6 0.3 0 --direction 0 1 0 > "$tmp/out" 2> /dev/null
check "face source with direction" grep -Eq $'^0\t0.67082039324993[0-9]*\t' "$tmp/out"
"$dgpc" polar "$tmp/quad.off" --vertex 0 > "$tmp/out" 2> /dev/null
check "OFF quad: diagonal r = sqrt 2" grep -q $'^2\t1.4142135623730951\t0.78539816339744' "$tmp/out"

# --- errors: non-zero exit and a single line naming the problem.
expect_error() {  # expect_error NAME CODE NEEDLE ARGS...
  local name=$1 code=$2 needle=$3
  shift 3
  "$dgpc" "$@" > /dev/null 2> "$tmp/err"
  local rc=$?
  check "$name: exit $code" test "$rc" -eq "$code"
  check "$name: one line" test "$(wc -l < "$tmp/err")" -eq 1
  check "$name: names the problem" grep -qF -- "$needle" "$tmp/err"
}
expect_error "no source" 2 "give one of --vertex" polar "$tmp/grid.obj"
expect_error "two sources" 2 "exactly one of" polar "$tmp/grid.obj" --vertex 1 --vertex 2
expect_error "bad number" 2 "--radius expects a number" polar "$tmp/grid.obj" --vertex 1 --radius abc
expect_error "unknown option" 2 "unknown option '--bogus'" polar "$tmp/grid.obj" --vertex 1 --bogus
expect_error "vertex out of range" 1 "source vertex 49 is out of range" polar "$tmp/grid.obj" --vertex 49
expect_error "missing file" 1 "cannot open file" polar "$tmp/none.obj" --vertex 0
expect_error "no such edge" 1 "share no edge" polar "$tmp/grid.obj" --edge 0 48 0.5
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n' > "$tmp/bad.obj"
expect_error "bad index" 1 "face 0 uses vertex 3, out of range" polar "$tmp/bad.obj" --vertex 0

# --- tolerated defects: a warning line before the stats; --strict refuses.
cp "$tmp/grid.obj" "$tmp/fin.obj"
{ echo "v 3.5 3 1"; echo "f 25 26 50"; } >> "$tmp/fin.obj"
"$dgpc" polar "$tmp/fin.obj" --vertex 0 > /dev/null 2> "$tmp/err"
check "fin tolerated" test $? -eq 0
check "defect warning" grep -q "^warning: 1 non-manifold edges" "$tmp/err"
check "stats still last" grep -Eq '^reached=' <(tail -n 1 "$tmp/err")
expect_error "strict fin" 1 "edge (24, 25) is shared by 3 faces" polar "$tmp/fin.obj" --vertex 0 --strict

echo "$passes passed, $failures failed"
test "$failures" -eq 0
