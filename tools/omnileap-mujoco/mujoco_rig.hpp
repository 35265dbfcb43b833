// The controller (through control/capi/omnileap_c.h only) closed around the
// MuJoCo plant at 1 kHz, and one scored jump on it with the built-in
// model's measurements and success criteria (hil/closed_loop/jump_trial.hpp:
// the same JumpResult, lift-off/touchdown rules and jumpSucceeded()).
#pragma once

#include <string>

#include "control/capi/omnileap_c.h"
#include "hil/closed_loop/jump_trial.hpp"
#include "mujoco_plant.hpp"

namespace omnileap::mjtool {

class MujocoRig {
 public:
  MujocoRig() = default;
  MujocoRig(const MujocoRig&) = delete;
  MujocoRig& operator=(const MujocoRig&) = delete;
  ~MujocoRig();

  // Generates the MJCF, loads it, creates the controller; false + message.
  bool init(const MjcfOptions& o, std::string& error);
  // Robot standing and settled at the world origin, controller reset there (STAND).
  void resetStanding();
  // One 1 ms tick: sensors -> omnileap_tick -> plant (motor law per physics step).
  void tick();
  // One scored jump from STAND (as hil::runJumpTrial on the built-in model).
  hil::JumpResult jump(const jump::JumpCommand& cmd, const hil::JumpTrialParams& p = hil::JumpTrialParams{});

  void setObserver(hil::TickObserver* o) { observer_ = o; }
  const MujocoPlant& plant() const { return plant_; }
  omnileap_controller* controller() { return ctrl_; }
  omnileap_status status() const;
  const hil::TickRecord& lastRecord() const { return rec_; }
  const omnileap_command& lastCommand() const { return cmd_; }
  double time() const { return plant_.time(); }

 private:
  void record();

  MujocoPlant plant_;
  void* storage_ = nullptr;
  omnileap_controller* ctrl_ = nullptr;
  omnileap_sensors sensors_{};
  omnileap_command cmd_{};
  hil::TickRecord rec_;
  hil::TickObserver* observer_ = nullptr;
};

}  // namespace omnileap::mjtool
