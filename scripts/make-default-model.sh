#!/usr/bin/env bash
# Makes data/object_model.json, the default object classifier that `map` uses: trained from the
# procedural meshes of `make-meshes` (20 per class, seed 1) plus the real meshes of
# ../shared/data/meshes/, every sample cleaned as real scans are (statistical outlier removal,
# RMLS resampling at 4 mm) before its features. About four minutes on two cores; deterministic.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
meshes="$(mktemp -d)"
trap 'rm -rf "$meshes"' EXIT
"$root/build/apps/kitchenmap" make-meshes -o "$meshes" --per-class 20 --seed 1 --quiet
"$root/build/apps/kitchenmap" train "$meshes" "$root/../shared/data/meshes" -o "$root/data/object_model.json" --seed 1 \
  --outlier-stddev 2 --resample-step 0.004
