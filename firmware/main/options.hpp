// omnileap-fw's command line: the bus options (SocketCAN or SLCAN), the
// shared run options (firmware/runtime/run_options.hpp), the usage text and
// the checks between them. Bad usage exits 2 with a message naming the option.
#pragma once

#include "firmware/runtime/cli.hpp"
#include "firmware/runtime/run_options.hpp"

namespace omnileap::fwmain {

struct RobotOptions {
  fwrt::RunOptions run;
  fwrt::NameList can_ifs, slcan_devs;  // at most one of them non-empty
};

// Parses argv; --help prints the usage and exits 0, bad usage exits 2.
RobotOptions parseRobotArgs(const fwrt::Cli& cli);

}  // namespace omnileap::fwmain
