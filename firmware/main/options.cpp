#include "firmware/main/options.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace omnileap::fwmain {

namespace {

const char* const kUsageHead = R"(usage: omnileap-fw BUSES [--program P] [run length] [logging] [real-time options]

The omnileap robot firmware: a cooperative 1 kHz loop (can_rx, estimate, plan,
control, safety, can_tx, log, monitor; firmware/README.md) that makes the robot
jump. It links no simulator: runs against the built-in model (--sim, --timing)
are omnileap-fw-sim's.

Buses (choose one):
  --can IF0,IF1,IF2,IF3[,IMU]  SocketCAN interfaces of buses 0..3 (and the IMU bus 4)
  --slcan DEV[,DEV...]    SLCAN USB-CAN adapters, one per bus, in bus order
)";

const char* const kUsageTicks = R"(Run length:
  --ticks N               ticks to run (default: until Ctrl-C or SIGTERM)
)";

const char* const kUsageTail =
    "Exit status: 0 ok, 1 runtime failure (bus, start-up, safe state, a log not written), 2 bad usage,\n"
    "4 log incomplete (frames or rows lost; not with --log-lossy-ok).\n";

// Options of the host tool: named, so a robot command line copied from a
// host run says where they went.
bool hostOnly(const char* a) {
  for (const char* h : {"--sim", "--fast", "--timing", "--paced", "--stress", "--json"})
    if (std::strcmp(a, h) == 0) return true;
  return false;
}

void checkBusList(const fwrt::Cli& cli, const fwrt::NameList& l) {
  if (l.size > fw::kIoBuses) cli.usageError("at most %d buses (4 actuator buses + the IMU bus)", fw::kIoBuses);
  for (int b = 0; b < l.size; ++b)
    if (l.names[b][0] == '\0') cli.usageError("empty name in the bus list");
  if (l.too_long) cli.usageError("a name in the bus list is longer than %d characters", int(fwrt::NameList::kNameCap - 1));
}

}  // namespace

RobotOptions parseRobotArgs(const fwrt::Cli& cli) {
  RobotOptions o;
  o.run = fwrt::RunOptions::defaults();
  int bus_choices = 0;
  for (int i = 1; i < cli.argc(); ++i) {
    const char* a = cli.arg(i);
    if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0) {
      for (const char* s : {kUsageHead, fwrt::kUsageProgram, kUsageTicks, fwrt::kUsageRunLength, fwrt::kUsageLogging,
                            fwrt::kUsageRealtime, kUsageTail})
        std::fputs(s, stdout);
      std::exit(0);
    } else if (std::strcmp(a, "--can") == 0) {
      fwrt::splitList(cli.value(i), o.can_ifs);
      ++bus_choices;
    } else if (std::strcmp(a, "--slcan") == 0) {
      fwrt::splitList(cli.value(i), o.slcan_devs);
      ++bus_choices;
    } else if (fwrt::parseRunOption(cli, i, o.run)) {
    } else if (hostOnly(a)) {
      cli.usageError("%s is omnileap-fw-sim's (the built-in model); the robot binary links no simulator", a);
    } else {
      cli.usageError("unknown option '%s'", a);
    }
  }
  if (bus_choices == 0) cli.usageError("choose the buses: --can IF0,IF1,IF2,IF3[,IMU] or --slcan DEV[,...]");
  if (bus_choices > 1) cli.usageError("choose only one of --can, --slcan");
  fwrt::checkRunOptions(cli, o.run, false);
  checkBusList(cli, o.can_ifs);
  checkBusList(cli, o.slcan_devs);
  return o;
}

}  // namespace omnileap::fwmain
