// The code's own worst case per stage, in instructions: the profile that
// `make bench` writes (tests/bench/fw_tick under callgrind, every run of every
// stage counted separately; build/bench/stage_instructions.txt), read by
// --timing --code-instr FILE. Lines:
//   stage NAME runs N max M mean X
//   tick runs N max M mean X
// ('#' starts a comment). Instruction counts do not depend on preemption or
// on the machine's load, so their maximum is the code's worst case.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace omnileap::fwsim {

struct CodeProfileRow {
  std::string name;  // a stage name, or "tick" for the whole tick
  uint64_t runs = 0;
  int64_t max_instructions = 0;
  double mean_instructions = 0.0;
};

struct CodeProfile {
  std::string path;
  std::vector<CodeProfileRow> rows;
  const CodeProfileRow* find(const std::string& name) const;
};

// false with err = "PATH:LINE: what is wrong" (or the OS error of the open).
bool readCodeProfile(const std::string& path, CodeProfile& out, std::string& err);

}  // namespace omnileap::fwsim
