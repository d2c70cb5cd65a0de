#!/usr/bin/env bash
# Regenerates the embedded demo session (data/demo_session) with the simulator: a procedural
# kitchen seen from 3 poses by a 320x240 RGB-D camera, then again with fronts 0 and 3 opened.
# Other sessions: build/apps/kitchenmap simulate -o DIR [--seed N] [--views N] [--laser] ...
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
rm -rf "$root/data/demo_session"
"$root/build/apps/kitchenmap" simulate -o "$root/data/demo_session" --views 3 --columns 320 --rows 240 \
  --open 0,3 --seed 1 --quiet
