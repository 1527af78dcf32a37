#!/usr/bin/env bash
# End-to-end checks of the dgpc command-line tool: output format, exact values
# on a planar grid, error exits and defect reports. Usage: cli_test.sh PATH/TO/dgpc
set -u
dgpc=$1
source "$(dirname "$0")/check_lib.sh"  # tmp, check, expect_error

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
cp "$tmp/quad.off" "$tmp/quad.off.ply"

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
# polar_ok X0 Y0 THETA0 RADIUS FILE: every line of a vertex closer than RADIUS to
# (X0, Y0) is the Euclidean polar coordinates of its grid vertex about that point,
# theta measured from the direction at angle THETA0, to 1e-12 (theta where
# r > 1e-9, on the circle); farther lines are never below the Euclidean distance.
polar_ok() {
  awk -F'\t' -v x0="$1" -v y0="$2" -v t0="$3" -v radius="$4" 'function abs(v) { return v < 0 ? -v : v }
    { pi = 3.141592653589793; x = $1 % 7 - x0; y = int($1 / 7) - y0; r = sqrt(x * x + y * y)
      if ($3 < 0 || $3 >= 2 * pi || $2 < r - 1e-12) bad = 1
      if (r >= radius) next
      if (abs($2 - r) > 1e-12) bad = 1
      if (r > 1e-9) { d = $3 - (atan2(y, x) - t0); d -= 2 * pi * int(d / (2 * pi)); if (d < 0) d += 2 * pi
                      if (d > 1e-12 && 2 * pi - d > 1e-12) bad = 1 } }
    END { exit bad || NR == 0 }' "$5"
}
# Edge point (3.5, 3), radius 1.2: exact values inside it, theta = 0 along a -> b = +x;
# every vertex closer than the radius is there, and nothing beyond the vertices
# one edge further out.
"$dgpc" polar "$tmp/grid.obj" --edge 24 25 0.5 --radius 1.2 > "$tmp/out" 2> "$tmp/err"
check "edge source: exact within the radius" polar_ok 3.5 3 0 1.2 "$tmp/out"
check "edge source: every vertex within the radius" awk -F'\t' 'BEGIN { for (v = 0; v < 49; v++) {
    x = v % 7 - 3.5; y = int(v / 7) - 3; if (sqrt(x * x + y * y) < 1.2) want[v] = 1 } }
  { delete want[$1]; if ($2 > 1.2 + 2 * sqrt(2)) bad = 1 } END { for (v in want) bad = 1; exit bad || NR >= 49 }' "$tmp/out"
# Face point (0.6, 0.3) in face 0 with direction +y: theta = 0 along +y.
"$dgpc" polar "$tmp/grid.obj" --face 0 0.6 0.3 0 --direction 0 1 0 > "$tmp/out" 2> /dev/null
check "face source with direction: one line per vertex" test "$(wc -l < "$tmp/out")" -eq 49
check "face source with direction: theta from +y" polar_ok 0.6 0.3 1.5707963267948966 100 "$tmp/out"
"$dgpc" polar "$tmp/quad.off" --vertex 0 > "$tmp/out" 2> /dev/null
check "OFF quad: diagonal r = sqrt 2" grep -q $'^2\t1.4142135623730951\t0.78539816339744' "$tmp/out"

# --- errors: non-zero exit and a single line naming the problem.
expect_error "no source" 2 "give one of --vertex" polar "$tmp/grid.obj"
expect_error "two sources" 2 "exactly one of" polar "$tmp/grid.obj" --vertex 1 --vertex 2
expect_error "bad number" 2 "--radius expects a number" polar "$tmp/grid.obj" --vertex 1 --radius abc
expect_error "unknown option" 2 "unknown option '--bogus'" polar "$tmp/grid.obj" --vertex 1 --bogus
expect_error "vertex out of range" 1 "source vertex 49 is out of range" polar "$tmp/grid.obj" --vertex 49
expect_error "missing file" 1 "cannot open file" polar "$tmp/none.obj" --vertex 0
expect_error "no such edge" 1 "share no edge" polar "$tmp/grid.obj" --edge 0 48 0.5
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n' > "$tmp/bad.obj"
expect_error "bad index" 1 "face 0 uses vertex 3, out of range" polar "$tmp/bad.obj" --vertex 0
expect_error "no command" 2 "missing command"
expect_error "unknown command" 2 "unknown command 'polr'" polr "$tmp/grid.obj"
expect_error "bad integer" 2 "--vertex expects an integer, got '1.5'" polar "$tmp/grid.obj" --vertex 1.5
expect_error "missing value" 2 "missing value for --radius" polar "$tmp/grid.obj" --vertex 1 --radius
expect_error "repeat below 1" 2 "--repeat must be at least 1" polar "$tmp/grid.obj" --vertex 1 --repeat 0
expect_error "info: unknown option" 2 "unknown option '--vertex'" info "$tmp/grid.obj" --vertex 1
expect_error "info: no mesh" 2 "missing MESH" info
expect_error "unknown format" 1 "unknown mesh format '.ply' (expected .obj or .off)" info "$tmp/quad.off.ply"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n' > "$tmp/zero.obj"  # OBJ indices start at 1
expect_error "OBJ parse error" 1 "$tmp/zero.obj:4: face 0 has vertex index 0 (OBJ indices start at 1)" info "$tmp/zero.obj"
# OFF files that end early or hold no counts, no face size, a bad vertex index.
off_error() {  # off_error NAME NEEDLE CONTENT
  printf '%b' "$3" > "$tmp/$1.off"
  expect_error "OFF $1" 1 "$tmp/$1.off$2" info "$tmp/$1.off"
}
off_error truncated ": unexpected end of file after line 4" 'OFF\n3 1 0\n0 0 0\n# long enough for its counts, yet ends early\n'
off_error no-counts ":2: expected vertex and face counts" 'OFF\n3\n0 0 0\n'
off_error negative ":2: invalid vertex or face count" 'OFF\n-3 1 0\n'
off_error face-size ":6: expected a vertex count for face 0" 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\nx 0 1 2\n'
off_error index ":6: face 0 has vertex index -5" 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 -5\n'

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
