#!/usr/bin/env bash
# Fetch OpenCV's sample stereo pairs, calibration files and the pedestrian
# video from Debian's opencv-doc package into data/opencv-samples/ (git-ignored).
# docs/design.md section 5.  Needs no root: `apt-get download` + `dpkg-deb -x`.
# Idempotent: does nothing when every file is already there.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
dest="${1:-$here/opencv-samples}"

files=()
for i in 01 02 03 04 05 06 07 08 09 11 12 13 14; do files+=("left$i.jpg" "right$i.jpg"); done
files+=(stereo_calib.xml left_intrinsics.yml vtest.avi)

missing=0
for f in "${files[@]}"; do [ -s "$dest/$f" ] || missing=1; done
if [ "$missing" -eq 0 ]; then
  echo "opencv samples: all ${#files[@]} files present in $dest"
  exit 0
fi

for tool in apt-get dpkg-deb; do
  command -v "$tool" > /dev/null || { echo "error: $tool not found (a Debian-like system is needed)" >&2; exit 1; }
done

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
echo "opencv samples: downloading Debian package opencv-doc ..."
if ! (cd "$tmp" && apt-get download opencv-doc > "$tmp/apt.log" 2>&1); then
  cat "$tmp/apt.log" >&2
  echo "error: 'apt-get download opencv-doc' failed: is the apt mirror reachable (try 'apt-get update')?" >&2
  exit 1
fi
deb="$(ls "$tmp"/opencv-doc_*.deb 2> /dev/null | head -n 1)"
[ -n "$deb" ] || { echo "error: apt-get download produced no opencv-doc .deb" >&2; exit 1; }
dpkg-deb -x "$deb" "$tmp/x"

src="$tmp/x/usr/share/doc/opencv-doc/examples/data"
mkdir -p "$dest"
for f in "${files[@]}"; do
  if [ -f "$src/$f" ]; then
    cp "$src/$f" "$dest/$f"
  elif [ -f "$src/$f.gz" ]; then
    gunzip -c "$src/$f.gz" > "$dest/$f"
  else
    echo "error: $f not found in $(basename "$deb")" >&2
    exit 1
  fi
done
echo "opencv samples: copied ${#files[@]} files into $dest"
