// Per-module parameter files. Each module of control/, drivers/, hil/ and
// firmware/ that needs tuned numbers owns one header here: its types and the
// Mini Cheetah values. These values are the same for every robot config: a
// config's omnileap_config.hpp cannot override one (defining, say, kTiming
// again would be a redefinition). Values that differ per robot are the
// config's own (kRobot, kVmc, kProtocol, ... in omnileap_config.hpp); to vary
// a module parameter per robot, move it there the same way.
#pragma once

#include "common/planner_params.hpp"
#include "common/vmc_extra_params.hpp"
#include "common/flight_params.hpp"
#include "common/wbc_params.hpp"
#include "common/jump_params.hpp"
#include "common/estimator_params.hpp"
#include "common/can_params.hpp"
#include "common/sim_params.hpp"
#include "common/timing_params.hpp"
#include "common/safety_params.hpp"
