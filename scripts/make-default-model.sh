#!/usr/bin/env bash
# Makes data/object_model.json, the default object classifier that `map` uses: trained from the
# procedural meshes of `make-meshes` (20 per class, seed 1) plus the real meshes of
# ../shared/data/meshes/, every sample cleaned as real scans are (statistical outlier removal,
# RMLS resampling at 4 mm) before its features. Range noise up to 10 mm: the objects of a map come
# out of models fused from camera scans with centimetres of range noise at 1.5-2 m, and a model
# that saw at most 3 mm took most of them for plates (docs/benchmarks.md, issue 8). A second
# classifier, for the objects whose top no sensor saw, learns from views cut off at the top
# (train's --cut-views). About six minutes on two cores; deterministic.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
meshes="$(mktemp -d)"
trap 'rm -rf "$meshes"' EXIT
"$root/build/apps/kitchenmap" make-meshes -o "$meshes" --per-class 20 --seed 1 --quiet
"$root/build/apps/kitchenmap" train "$meshes" "$root/../shared/data/meshes" -o "$root/data/object_model.json" --seed 1 \
  --outlier-stddev 2 --resample-step 0.004 --noise 0 0.003 0.006 0.01
