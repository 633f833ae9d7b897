#!/usr/bin/env bash
# Set-up + build + the main job: the operator application `dartcatch` on the embedded simulator
# (drives enabled, board at home; pick a target, Arm, Throw). Extra arguments go to it
# (`dartcatch --help`). Without a display there is no window to show: the headless closed loop
# (`dartcatch-cli simulate`) runs instead and says so.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh release
if [[ -z "${DISPLAY:-}" && -z "${WAYLAND_DISPLAY:-}" ]]; then
  echo "run.sh: no display (DISPLAY and WAYLAND_DISPLAY are unset), so no window can be shown." >&2
  echo "run.sh: running 20 simulated throws headless instead (dartcatch-cli simulate)." >&2
  echo "run.sh: for the window, run this on a desktop, or: xvfb-run -a build/release/app/dartcatch --screenshot shot.png --quit-after 5" >&2
  exec build/release/app/dartcatch-cli simulate --throws 20 --target T20 "$@"
fi
exec build/release/app/dartcatch "$@"
