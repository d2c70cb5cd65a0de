#pragma once
// The registration options that `register`, `merge` and `map` share: every policy and parameter of
// RegistrationParams, by name.
#include <CLI/CLI.hpp>

#include "registration/edge_refinement.h"
#include "registration/registration.h"

namespace kitchenmap::app {

void addRegistrationOptions(CLI::App& sub, RegistrationParams& params);
// The multi-view commands' (`merge`, `map`) second pass over the pose graph's edges.
void addEdgeRefinementOptions(CLI::App& sub, EdgeRefinementParams& params);

}  // namespace kitchenmap::app
