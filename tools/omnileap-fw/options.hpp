// omnileap-fw's command line: the usage text, the parsed options and the
// checks between them (which options belong together). Bad usage exits 2
// with a message naming the option (tools/common/cli_args.hpp).
#pragma once

#include <string>
#include <vector>

namespace omnileap::fwtool {

struct Options {
  bool sim = false;
  std::vector<std::string> can_ifs, slcan_devs;
  std::string program_text;
  bool repeat = false;
  double dwell = 0.5;
  long long ticks = -1;
  bool fast = false;
  long long tick_us = 0;  // 0: the real period; else the wall tick (robot time stays 1 ms per tick)
  bool no_overrun_safe = false;  // K consecutive overruns counted, not forcing the safe state
  std::string log_can, log_csv, json;
  long long timing = 0;
  bool paced = false, stress = false;
  int priority = -1;  // -1 = default for the mode
  int cpu = 1;        // set from config::kTiming.control_cpu by parseArgs
  bool no_rt = false;
  bool tsc = false;
  int startup_hold = -1;  // -1: config (5 for --sim)
};

extern const char* const kUsage;

// Parses argv; --help prints kUsage and exits 0, bad usage exits 2.
Options parseArgs(int argc, char** argv);

}  // namespace omnileap::fwtool
