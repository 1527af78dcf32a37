#!/usr/bin/env bash
# End-to-end checks of `dgpc relax` (issue 11): the output mesh keeps the vertex
# order and faces, stays in the plane of a planar input, improves a jittered grid,
# leaves a uniform one alone, and bad arguments exit non-zero with one clear line.
# Usage: relax_test.sh PATH/TO/dgpc
set -u
dgpc=$1
source "$(dirname "$0")/check_lib.sh"  # tmp, check, expect_error

# A 12x12 triangle grid in z = 0, interior vertices jittered by up to 0.3
# (a fixed linear congruential sequence), and the same grid unjittered, as OBJ;
# a quad grid as OFF.
grid() {  # grid JITTER
  awk -v jitter="$1" 'BEGIN {
    s = 12345
    for (j = 0; j <= 12; j++) for (i = 0; i <= 12; i++) {
      x = i; y = j
      if (i > 0 && i < 12 && j > 0 && j < 12) {
        s = (s * 1103515245 + 12345) % 2147483648; x += jitter * (2 * s / 2147483648 - 1)
        s = (s * 1103515245 + 12345) % 2147483648; y += jitter * (2 * s / 2147483648 - 1)
      }
      printf "v %.10f %.10f 0\n", x, y
    }
    for (j = 0; j < 12; j++) for (i = 0; i < 12; i++) {
      a = j * 13 + i + 1
      printf "f %d %d %d\nf %d %d %d\n", a, a + 1, a + 14, a, a + 14, a + 13
    }
  }'
}
grid 0.3 > "$tmp/jitter.obj"
grid 0 > "$tmp/uniform.obj"
awk 'BEGIN { print "OFF"; print 64, 49, 0
  for (j = 0; j < 8; j++) for (i = 0; i < 8; i++) printf "%d %d 0\n", i, j
  for (j = 0; j < 7; j++) for (i = 0; i < 7; i++) { a = j * 8 + i; printf "4 %d %d %d %d\n", a, a + 1, a + 9, a + 8 } }' \
  > "$tmp/quads.off"
centre=84  # vertex (6, 6)

# --- jittered grid, OBJ in and out
"$dgpc" relax "$tmp/jitter.obj" --vertex $centre --radius 4 --output "$tmp/out.obj" 2> "$tmp/err"
check "relax exits 0" test $? -eq 0
check "stats line last" grep -Eq '^moved=[0-9]+ kept=[0-9]+ min_angle_before=[0-9.]+ min_angle_after=[0-9.]+ max_surface_distance=[-0-9.e+]+ ms=[0-9.]+$' <(tail -n 1 "$tmp/err")
stats=$(tail -n 1 "$tmp/err")
field() { echo "$stats" | tr ' ' '\n' | awk -F= -v k="$1" '$1 == k { print $2 }'; }
check "some vertices moved" test "$(field moved)" -gt 10
check "some kept (the disk's boundary)" test "$(field kept)" -gt 0
check "min angle increases" awk -v a="$(field min_angle_before)" -v b="$(field min_angle_after)" 'BEGIN { exit !(b > a) }'
check "on the surface" awk -v d="$(field max_surface_distance)" 'BEGIN { exit !(d < 1e-12) }'
check "same vertex count" test "$(grep -c '^v ' "$tmp/out.obj")" -eq 169
check "same faces" diff <(grep '^f ' "$tmp/jitter.obj") <(grep '^f ' "$tmp/out.obj")
check "stays in the plane" awk '$1 == "v" && $4 != 0 { bad = 1 } END { exit bad }' "$tmp/out.obj"
check "17 significant digits" grep -Eq '^v [-0-9.e]{17,} ' "$tmp/out.obj"
# Vertices farther than the radius from the centre (straight lines: the plane) keep their coordinates.
check "outside the disk unchanged" awk 'FNR == 1 { file++ } $1 == "v" { n[file]++; x[file, n[file]] = $2; y[file, n[file]] = $3 }
  END { cx = x[1, 85]; cy = y[1, 85]
        for (k = 1; k <= n[1]; k++) if ((x[1, k] - cx) ^ 2 + (y[1, k] - cy) ^ 2 > 16.1 &&
            (x[1, k] != x[2, k] || y[1, k] != y[2, k])) bad = 1
        exit bad || n[1] != n[2] }' "$tmp/jitter.obj" "$tmp/out.obj"
moved=$(awk 'FNR == 1 { file++ } $1 == "v" { n[file]++; x[file, n[file]] = $2; y[file, n[file]] = $3 }
  END { for (k = 1; k <= n[1]; k++) if (x[1, k] != x[2, k] || y[1, k] != y[2, k]) m++; print m + 0 }' \
  "$tmp/jitter.obj" "$tmp/out.obj")
check "moved count matches the file" test "$moved" -eq "$(field moved)"

# --- edge and face sources, several passes on the previous surface
"$dgpc" relax "$tmp/jitter.obj" --edge 84 85 0.5 --radius 3 --beta 0.8 --iterations 5 --passes 3 \
  --reproject previous --output "$tmp/out2.obj" 2> "$tmp/err"
check "edge source, passes" test $? -eq 0
check "passes stay in the plane" awk '$1 == "v" && $4 != 0 { bad = 1 } END { exit bad }' "$tmp/out2.obj"
face=$(awk '$1 == "f" { n++; if ($2 == 85 && $3 == 86) { print n - 1; exit } }' "$tmp/jitter.obj")
point=$(awk '$1 == "v" { n++; v[n] = $2 " " $3 } END { split(v[85], a, " "); split(v[86], b, " "); split(v[99], c, " ");
  printf "%.12f %.12f 0", (a[1] + b[1] + c[1]) / 3, (a[2] + b[2] + c[2]) / 3 }' "$tmp/jitter.obj")
"$dgpc" relax "$tmp/jitter.obj" --face "$face" $point --radius 3 --output "$tmp/out3.obj" 2> "$tmp/err"
check "face source" test $? -eq 0

# --- a uniform grid does not move (beyond 1e-12); OFF quads in and out
"$dgpc" relax "$tmp/uniform.obj" --vertex $centre --radius 5 --iterations 30 --output "$tmp/u.obj" 2> /dev/null
check "uniform grid unchanged" awk 'FNR == 1 { file++ } $1 == "v" { n[file]++; x[file, n[file]] = $2; y[file, n[file]] = $3 }
  END { for (k = 1; k <= n[1]; k++) { d = (x[1, k] - x[2, k]) ^ 2 + (y[1, k] - y[2, k]) ^ 2; if (d > 1e-24) bad = 1 }
        exit bad }' "$tmp/uniform.obj" "$tmp/u.obj"
"$dgpc" relax "$tmp/quads.off" --vertex 27 --radius 3 --output "$tmp/q.off" 2> "$tmp/err"
check "OFF out" test "$(head -n 2 "$tmp/q.off" | tr '\n' ' ')" = "OFF 64 49 0 "
check "OFF faces kept" diff <(tail -n 49 "$tmp/quads.off") <(tail -n 49 "$tmp/q.off")
check "OFF stats" grep -Eq '^moved=[0-9]+ kept=' <(tail -n 1 "$tmp/err")

# --- errors: non-zero exit and one line naming the problem
j="$tmp/jitter.obj"
o="$tmp/e.obj"
expect_error "no radius" 2 "relax needs --radius" relax "$j" --vertex 1 --output "$o"
expect_error "no output" 2 "relax needs --output" relax "$j" --vertex 1 --radius 2
expect_error "bad extension" 2 "--output must end in .obj or .off" relax "$j" --vertex 1 --radius 2 --output "$tmp/e.ply"
expect_error "bad reproject" 2 "--reproject expects original or previous" relax "$j" --vertex 1 --radius 2 --reproject x --output "$o"
expect_error "no source" 2 "give one of --vertex" relax "$j" --radius 2 --output "$o"
expect_error "beta 0" 1 "beta must be in (0, 1]" relax "$j" --vertex 84 --radius 2 --beta 0 --output "$o"
expect_error "beta 2" 1 "beta must be in (0, 1]" relax "$j" --vertex 84 --radius 2 --beta 2 --output "$o"
expect_error "negative radius" 1 "radius must be a finite number > 0" relax "$j" --vertex 84 --radius -1 --output "$o"
expect_error "0 iterations" 1 "iterations must be >= 1" relax "$j" --vertex 84 --radius 2 --iterations 0 --output "$o"
expect_error "0 passes" 1 "passes must be >= 1" relax "$j" --vertex 84 --radius 2 --passes 0 --output "$o"
expect_error "vertex out of range" 1 "source vertex 169 is out of range" relax "$j" --vertex 169 --radius 2 --output "$o"
check "no file written on error" test ! -e "$o"

echo "$passes passed, $failures failed"
test "$failures" -eq 0
