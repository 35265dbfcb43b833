// One jump of a randomised sweep, the same whether it runs inside the sweep
// or alone (--replay-draw): a closed loop freshly built on the draw's plant
// (the caller constructs it: ClosedLoop(plantSimConfig(d), plantRobot(d))),
// the robot stood up and settled, kSettleTicks ticks of the controller on
// the model, then the draw's command scored by runJumpTrial(). Nothing
// carries over between draws, so draw K's result depends on (seed, K) only.
#pragma once

#include "hil/closed_loop/jump_trial.hpp"
#include "hil/closed_loop/robot_draw.hpp"

namespace omnileap::hil {

inline constexpr int kSettleTicks = 200;  // controller on the model before the command (as omnileap-sim)

jump::JumpCommand drawCommand(const RobotDraw& d);
// `loop` must be freshly constructed from d (see above).
JumpResult runDrawTrial(ClosedLoop& loop, const RobotDraw& d, const JumpTrialParams& p = JumpTrialParams{});

}  // namespace omnileap::hil
