#!/usr/bin/env bash
# Set up, then run the default test suite (the labelled long checks are not in it).
set -euo pipefail
cd "$(dirname "$0")"
./setup.sh
cd build && ctest --output-on-failure -j"$(nproc)" -LE long
