// Parameters of the wbc module (types and Mini Cheetah defaults), in
// namespace omnileap::config. Owned by that module; see module_params.hpp.
#pragma once

#include "common/config_types.hpp"

namespace omnileap::config {

}  // namespace omnileap::config
