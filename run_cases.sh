#!/usr/bin/env bash
# The main job: set up, then solve the paper's two Table 1 cases into out/<case>/.
set -euo pipefail
cd "$(dirname "$0")"
./setup.sh
for c in cases/erodible_bed.toml cases/rigid_bed.toml; do ./build/app/gwflow solve "$c"; done
