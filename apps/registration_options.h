#pragma once
// The registration options that `register` and `merge` share: every policy and parameter of
// RegistrationParams, by name.
#include <CLI/CLI.hpp>

#include "registration/registration.h"

namespace kitchenmap::app {

void addRegistrationOptions(CLI::App& sub, RegistrationParams& params);

}  // namespace kitchenmap::app
