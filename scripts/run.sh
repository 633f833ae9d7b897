#!/usr/bin/env bash
# Set-up + build + the main job on the embedded simulator. Extra arguments go to the job.
# Until the operator GUI exists, the main job is the headless closed-loop run of the thesis's
# positioning tasks (dartcatch-cli move) on the simulated robot.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh release
exec build/release/app/dartcatch-cli move "$@"
