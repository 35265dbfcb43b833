// Per-module parameter files. Each module of control/, drivers/, hil/ and
// firmware/ that needs tuned numbers owns one header here: its types and the
// Mini Cheetah values. These values are the same for every robot config: a
// config's omnileap_config.hpp cannot override one (defining, say, kTiming
// again would be a redefinition). Values that differ per robot are the
// config's own (kRobot, kVmc, kProtocol, ... in omnileap_config.hpp); to vary
// a module parameter per robot, move it there the same way.
#pragma once

#include "linker-free-config/params/planner_params.hpp"
#include "linker-free-config/params/vmc_extra_params.hpp"
#include "linker-free-config/params/flight_params.hpp"
#include "linker-free-config/params/wbc_params.hpp"
#include "linker-free-config/params/jump_params.hpp"
#include "linker-free-config/params/estimator_params.hpp"
#include "linker-free-config/params/can_params.hpp"
#include "linker-free-config/params/sim_params.hpp"
#include "linker-free-config/params/timing_params.hpp"
#include "linker-free-config/params/safety_params.hpp"
