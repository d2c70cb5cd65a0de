#pragma once
// The registration options that `register`, `merge` and `map` share: every policy and parameter of
// RegistrationParams, by name; and those of multi-view registration that `merge` and `map` share.
#include <CLI/CLI.hpp>

#include "registration/edge_refinement.h"
#include "registration/merge.h"
#include "registration/registration.h"

namespace kitchenmap::app {

void addRegistrationOptions(CLI::App& sub, RegistrationParams& params);
// The multi-view commands' (`merge`, `map`) options: which scans are registered against which,
// when a registration fails, the sensor poses' weight, the fused model, the registration options
// above and the second pass over the pose graph's edges.
void addMergeOptions(CLI::App& sub, MergeParams& params);

}  // namespace kitchenmap::app
