#!/usr/bin/env bash
# Issue 9, item 3, through the command-line tool: the fuzzer's and reviewers'
# reproducers. Usage: robustness_test.sh PATH/TO/dgpc
set -u
dgpc=$1
source "$(dirname "$0")/check_lib.sh"  # tmp, check, expect_error

# --- The near-hang: 8 vertices, 49M pops (10.8 s) before the work bound of 54 pops per node.
printf 'v -1 0 -1\nv 1 1 0\nv -1 0 0\nv 1 1 -1\nv -1 1 -1\nv -1 0 0\nv 1 1 -1\nv -1 1 -1\n' > "$tmp/hang.obj"
printf 'f 4 1 5 8\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\n' >> "$tmp/hang.obj"
timeout 20 "$dgpc" polar "$tmp/hang.obj" --edge 3 0 0.37 > "$tmp/out" 2> "$tmp/err"
check "near-hang: exits 0 in time" test $? -eq 0
check "near-hang: 8 vertices" test "$(wc -l < "$tmp/out")" -eq 8
check "near-hang: at most 54 pops per node" awk -F'[= ]' '/^reached=/ { ok = $4 <= 54 * 8 } END { exit !ok }' "$tmp/err"
check "near-hang: coincident vertices warned" grep -q '^warning: 3 coincident_vertices' "$tmp/err"
check "near-hang: zero-length edge warned" grep -q '^warning: 1 zero_length_edges' "$tmp/err"
expect_error "near-hang --strict" 1 "vertices 2 and 5 coincide" polar "$tmp/hang.obj" --edge 3 0 0.37 --strict
expect_error "info --strict" 1 "vertices 2 and 5 coincide" info "$tmp/hang.obj" --strict

# --- A zero-length edge at the source: 5x5 quad grid, vertex 11 moved onto 12.
{
  for j in 0 1 2 3 4; do for i in 0 1 2 3 4; do
    if [ $((j * 5 + i)) -eq 11 ]; then echo "v 2 2 0"; else echo "v $i $j 0"; fi
  done; done
  for j in 0 1 2 3; do for i in 0 1 2 3; do
    a=$((j * 5 + i + 1)); echo "f $a $((a + 1)) $((a + 6)) $((a + 5))"
  done; done
} > "$tmp/zero.obj"
"$dgpc" polar "$tmp/zero.obj" --vertex 12 > "$tmp/out" 2> "$tmp/err"
check "zero-length: exits 0" test $? -eq 0
check "zero-length: warning line" grep -q '^warning: 1 zero_length_edges' "$tmp/err"
# r exact; theta = atan2 - atan2(-1, -1) (theta = 0 along 12 -> 6, the first non-degenerate edge).
check "zero-length: r exact, theta Euclidean up to the base rotation" awk -F'\t' '
  { x = $1 % 5 - 2; y = int($1 / 5) - 2; if ($1 == 11) { x = 0; y = 0 }
    d = sqrt(x * x + y * y) - $2; if (d > 1e-12 || d < -1e-12) bad = 1
    if (x != 0 || y != 0) {
      t = atan2(y, x) - atan2(-1, -1) - $3; pi = 3.141592653589793
      while (t > pi) t -= 2 * pi; while (t < -pi) t += 2 * pi
      if (t > 1e-12 || t < -1e-12) bad = 1 } }
  END { exit bad || NR != 25 }' "$tmp/out"

# --- Cancellation next to a far vertex: r(2) was 1, below the straight line 2.
printf 'v 0 0 0\nv 1 0 0\nv 2 0 0\nv -1e17 1 0\nf 1 2 4\nf 2 3 4\n' > "$tmp/far.obj"
"$dgpc" polar "$tmp/far.obj" --vertex 0 > "$tmp/out" 2> /dev/null
check "cancellation: r(2) = 2" grep -q $'^2\t2\t' "$tmp/out"

# --- Duplicate faces: a face source on either copy reaches the whole grid.
{
  for j in 0 1 2 3 4; do for i in 0 1 2 3 4; do echo "v $i $j 0"; done; done
  for j in 0 1 2 3; do for i in 0 1 2 3; do
    a=$((j * 5 + i + 1)); echo "f $a $((a + 1)) $((a + 6)) $((a + 5))"
  done; done
  echo "f 12 13 8 7"  # face 5 again, reversed
} > "$tmp/dup.obj"
"$dgpc" polar "$tmp/dup.obj" --face 16 1.4 1.3 0 > "$tmp/out" 2> "$tmp/err"
check "duplicate: all 25 vertices from the dropped copy" test "$(wc -l < "$tmp/out")" -eq 25
check "duplicate: warning line" grep -q '^warning: 1 duplicate_faces' "$tmp/err"
check "duplicate: no cut edges" test "$(grep -c 'non-manifold' "$tmp/err")" -eq 0
expect_error "duplicate --strict" 1 "face 16 duplicates face 5" info "$tmp/dup.obj" --strict

# --- OBJ reading: refused by line, or read whole.
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\n' > "$tmp/three"
{ cat "$tmp/three"; echo "f 1 2 4294967299"; } > "$tmp/wrap.obj"
expect_error "index past 2^32" 1 "wrap.obj:4: face 0 has vertex index 4294967299, beyond 32 bits" info "$tmp/wrap.obj"
printf 'v 0 0 0\nv 1 0\n' > "$tmp/two.obj"
expect_error "two coordinates" 1 "two.obj:2: vertex 1 has 2 coordinates" info "$tmp/two.obj"
printf 'v 0 0 abc\n' > "$tmp/abc.obj"
expect_error "non-numeric coordinate" 1 "abc.obj:1: vertex coordinate 'abc' is not a number" info "$tmp/abc.obj"
awk 'BEGIN { for (k = 0; k < 300; k++) printf "v %.17g %.17g 0\n", cos(2 * 3.141592653589793 * k / 300), sin(2 * 3.141592653589793 * k / 300)
  printf "f"; for (k = 1; k <= 300; k++) printf " %d", k; print "" }' > "$tmp/ngon.obj"
check "300-gon kept whole" grep -q '^vertices=300 faces=1 corners=300 ' <("$dgpc" info "$tmp/ngon.obj")

# --- OFF header of 1e9 vertices in a 22-byte file (allocated 23 GB).
printf 'OFF\n1000000000 1 0\n' > "$tmp/big.off"
expect_error "OFF counts beyond the file" 1 "the header declares 1000000000 vertices and 1 faces, more than" info "$tmp/big.off"

# --- Arguments out of scale.
expect_error "eps 1e308" 1 "eps must be finite and >= 0, at most 1e-3" polar "$tmp/zero.obj" --vertex 0 --eps 1e308
"$dgpc" polar "$tmp/dup.obj" --vertex 12 --direction 1 0 0 > "$tmp/unit" 2> /dev/null
"$dgpc" polar "$tmp/dup.obj" --vertex 12 --direction 1e200 0 0 > "$tmp/huge" 2> /dev/null
check "direction 1e200 0 0 = direction 1 0 0" cmp -s "$tmp/unit" "$tmp/huge"
check "direction output not empty" test -s "$tmp/unit"

echo "robustness_test: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
