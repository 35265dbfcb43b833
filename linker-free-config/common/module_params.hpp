// Per-module parameter files. Each module of control/, drivers/, hil/ and
// firmware/ that needs tuned numbers owns one header here: its types and the
// Mini Cheetah defaults. A robot config may override any of them in its own
// omnileap_config.hpp.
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
