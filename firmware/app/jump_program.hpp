// A jump program: the sequence of jump commands the firmware issues, parsed
// from "direction_deg:distance_m[:yaw_deg],..." (e.g. "0:0.15,90:0.1:30").
// Each command is issued once the controller has stood for dwell seconds
// (after start-up or after the previous landing); with repeat the sequence
// starts over after the last jump. Fixed capacity, no heap.
#pragma once

#include <cstddef>

#include "control/jump/jump_command.hpp"

namespace omnileap::fw {

inline constexpr int kMaxProgram = 64;

struct JumpProgram {
  jump::JumpCommand cmd[kMaxProgram];
  int size = 0;
  bool repeat = false;
  double dwell_s = 0.5;  // standing time before each jump
};

// Parses text into out; on failure returns false and writes a one-line
// reason (naming the offending item) into err. Every jump passes
// jump::validateJumpCommand (finite, within the reach: the same rule as
// omnileap-sim's); an empty text, an empty item or a field that is not a
// whole finite number is refused. err_cap >= 256 keeps every reason whole.
bool parseJumpProgram(const char* text, JumpProgram& out, char* err, size_t err_cap);

}  // namespace omnileap::fw
