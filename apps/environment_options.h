#pragma once
// The environment-modelling options that `segment` and `map` share: table heights, plane pieces,
// front sizes and object clustering, by name.
#include <CLI/CLI.hpp>

#include "segmentation/environment.h"

namespace kitchenmap::app {

void addEnvironmentOptions(CLI::App& sub, EnvironmentParams& params);

}  // namespace kitchenmap::app
