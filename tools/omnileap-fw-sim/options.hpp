// omnileap-fw-sim's command line: the built-in model (--sim), the host-only
// run and timing options (--fast, --timing, --paced, --stress, --json), the
// run options it shares with the robot binary (firmware/runtime/run_options.hpp),
// the usage text and the checks between them. Bad usage exits 2 with a
// message naming the option.
#pragma once

#include <string>

#include "firmware/app/jump_program.hpp"
#include "firmware/runtime/cli.hpp"
#include "firmware/runtime/run_options.hpp"
#include "hil/emulator/fault_spec.hpp"

namespace omnileap::fwsim {

struct SimOptions {
  fwrt::RunOptions run;
  bool sim = false;    // implied by --timing
  bool fast = false;   // back to back instead of paced at 1 kHz
  long long timing = 0;
  bool paced = false, stress = false;
  std::string json;
  std::string code_instr;  // --code-instr FILE: the per-stage instruction profile (code_profile.hpp)
  hil::FaultInjector faults;  // --fault SPEC (--sim only)
};

// Parses argv; --help prints the usage and exits 0, bad usage exits 2.
SimOptions parseSimArgs(const fwrt::Cli& cli);

// The jump program: --program, or for --timing without one every phase and
// the 500 Hz WBC, forward and back, long and short, repeated.
void loadSimProgram(const fwrt::Cli& cli, const SimOptions& o, fw::JumpProgram& program);

}  // namespace omnileap::fwsim
