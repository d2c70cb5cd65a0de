#!/usr/bin/env bash
# Installs the dependencies, builds, and runs every test (ctest).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
cd "$root/build"
ctest --output-on-failure -j "${KITCHENMAP_JOBS:-$(nproc)}"
