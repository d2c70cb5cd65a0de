#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the main job on the embedded demo session.
# Output goes to ./out/demo (or the directory given as the first argument).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/out/demo}"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
"$root/build/apps/kitchenmap" map -o "$out"
