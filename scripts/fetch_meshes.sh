#!/usr/bin/env bash
# Fetches real test meshes from Debian's libcgal-demo package into .cache/meshes/
# (apt-get download + dpkg -x; nothing is committed). Prints the folder.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out="$root/.cache/meshes"
wanted=(bunny00.off elephant.off eight.off fandisk.off)
have=1
for m in "${wanted[@]}"; do [ -s "$out/$m" ] || have=0; done
if [ "$have" -eq 0 ]; then
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  (cd "$tmp" && apt-get download libcgal-demo > /dev/null 2>&1) || {
    [ "$(id -u)" -eq 0 ] && apt-get update -q > /dev/null && (cd "$tmp" && apt-get download libcgal-demo > /dev/null)
  }
  dpkg -x "$tmp"/libcgal-demo_*.deb "$tmp/x"
  mkdir -p "$out"
  tar -xzf "$tmp/x/usr/share/doc/libcgal-dev/data.tar.gz" -C "$tmp" "${wanted[@]/#/data/meshes/}"
  for m in "${wanted[@]}"; do cp "$tmp/data/meshes/$m" "$out/$m"; done
fi
echo "$out"
