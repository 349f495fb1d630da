#!/usr/bin/env bash
# Set up, then run the default test suite (the checks labelled long or regression are not in it).
set -euo pipefail
cd "$(dirname "$0")"
./setup.sh
cd build && ctest --output-on-failure -j"$(nproc)" -LE "long|regression"
