#!/usr/bin/env bash
# Regenerate data/stereo_opencv_samples.yml: the stereo calibration of OpenCV's sample
# pairs 01-09 (9x6 inner corners, 25 mm squares) computed by `cgakin calibrate`.
#   bash data/make_calibration.sh [path/to/cgakin]    (default: build/dev/cgakin)
# Needs data/opencv-samples (bash data/fetch_opencv_samples.sh).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cli="${1:-$here/../build/dev/cgakin}"
[ -x "$cli" ] || { echo "error: $cli not found: build it first (make build)" >&2; exit 1; }
bash "$here/fetch_opencv_samples.sh" > /dev/null
cd "$here"
"$cli" calibrate --board 9x6 --square 0.025 \
  --left-glob 'opencv-samples/left0*.jpg' --right-glob 'opencv-samples/right0*.jpg' \
  -o stereo_opencv_samples.yml
