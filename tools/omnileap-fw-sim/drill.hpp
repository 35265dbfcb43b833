// A fault drill of omnileap-fw-sim --sim --fault SPEC: the faults applied to
// the built-in model at their tick (hil/emulator/fault_spec), and what the
// firmware did about them, seen from the model's side of the buses: every
// command frame the motors received is checked against the supervisor's
// limits (fw::safetyBounds, plus one wire quantisation step) and for the
// damped safe command (kp 0, tau_ff 0, kd = safe_kd); the first damped frame
// is the first tick after the fault whose command frames (those that
// reached a motor) are all damped. At the end one line
// per run, which tools/fault-drill.sh reads:
//   drill FAULT: fault at tick A (phase P); safe state at tick B (CAUSE); first damped frame
//   at tick C; out-of-limit frames N of M
#pragma once

#include <cstdint>

#include "firmware/app/firmware_app.hpp"
#include "hil/emulator/fault_spec.hpp"

namespace omnileap::fwsim {

struct Drill {
  hil::FaultInjector faults;
  // Filled while running (control thread).
  int64_t tick = 0;              // firmware ticks seen (hook calls)
  int64_t first_damped_tick = -1;
  int64_t safe_tick = -1;
  uint64_t frames = 0, out_of_limit = 0;
  int damped_in_tick = 0;        // damped command frames in the current tick
  int frames_in_tick = 0;        // command frames in the current tick (fewer than 12 when a bus is off)
  const char* phase_at_fault[hil::FaultInjector::kMax] = {};  // controller phase when each fault began

  bool active() const { return faults.size() > 0; }
  // Before the model tick that follows firmware tick `tick`.
  void beforeModelTick(hil::ActuatorEmulator& emu, const fw::FirmwareApp& app);
  static void onCommand(void* self, int joint, const JointCommand& c);
  // The summary line(s) on stdout.
  void report(const char* prog, const fw::FirmwareApp& app) const;
};

}  // namespace omnileap::fwsim
