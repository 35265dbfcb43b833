// omnileap-replay: replays a recorded CAN log (the firmware's --log-can log
// or a plain candump -L log). Mode fw: into the firmware, in-process and in
// lockstep, comparing what it sends with the recording (fw_replay.hpp).
// Mode bus: one side of the log onto SocketCAN or SLCAN at its recorded
// timing (bus_replay.hpp). Mode robot: on SocketCAN or emulated SLCAN adapters, answering a firmware
// process as the recorded robot did (robot_replay.hpp).
// Exit status: 0 match, 1 first difference (or the log cannot be read, a
// bus cannot be opened), 2 bad usage.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "fw_replay.hpp"
#include "platform/parse_number.hpp"
#include "bus_replay.hpp"
#include "comma_list.hpp"
#include "recording.hpp"
#include "robot_replay.hpp"

using namespace replay;

namespace {

const char* const kUsage = R"(usage: omnileap-replay fw LOG [options]
       omnileap-replay robot LOG (--slcan-pty | --can IF0,IF1,IF2,IF3,IF4) [--map ...] [--tick US]
       omnileap-replay bus LOG (--can IF0,...,IF4 | --slcan DEV0,...,DEV4) [--side fw|robot|all]
                           [--bus B,...] [--id HEX,...] [--speed X] [--loop N] [--map ...]

fw: replay LOG into the firmware. The firmware (every stage of the robot
binary's tick, in-process) runs tick by tick on buses that serve the
recording's robot-side frames (motor replies, IMU frames, error frames) at
the tick that read them, on a clock that reads tick x period; what it sends
in each tick is compared with what the recording says it sent then.
LOG is omnileap-fw's or omnileap-fw-sim's --log-can file (its '#' header
names the config, program, start-up hold, bus map and tick recovery) or a
plain candump -L log ("-" reads stdin, e.g. xz -dc LOG.xz | omnileap-replay fw -).

Comparison:
  (default)               exact: every frame bit-identical; else the first difference with
                          tick, bus, frame, decoded fields of both sides and 5 ticks of context
  --tolerance             decoded joint commands within tolerances (defaults: q_ref 0.01 rad,
                          qd_ref 0.1 rad/s, kp 1 N m/rad, kd 0.05 N m s/rad, tau_ff 0.2 N m);
                          a per-joint summary (max |d| with its tick, RMS); the first
                          difference beyond tolerance ends it: from that tick on the recorded
                          robot never saw the replayed commands (closed-loop divergence)
  --tol F=V,...           change tolerances (F: q_ref, qd_ref, kp, kd, tau_ff); implies --tolerance
  --context N             ticks of context before a difference (default 5)

A log without an omnileap header (candump -L on the robot's interfaces):
  --map IF=BUS,...        interface -> bus (0..3 the motor buses, 4 the IMU bus), e.g.
                          --map can0=0,can1=1,can2=2,can3=3,can4=4 (also overrides the header's)
  --tick US               tick period in us (default: the header's, else 1000)
  With T/R flags (candump -L -x, the firmware's view) ticks are cut from the
  timestamps: frame time - first frame's time, in periods, rounded down. Without them
  (a capture on the wire) ticks are counted from the frames the firmware sends
  (standard ID of a motor on that bus): one burst per tick, each motor's frame once,
  the mode frames first; a slot the firmware skipped under load leaves no burst. The
  robot's frames after tick k's burst are read at tick k + 1.
  --program P, --dwell S, --repeat, --startup-hold N
                          the run the log was recorded with (as omnileap-fw's options;
                          default: the header's, else no program, 0.5 s, the config's hold)

robot: answer a firmware on the bus as the recorded robot did. Once the firmware
has sent, on every bus, as many frames as the recording's tick k holds, the
recording's robot-side frames of tick k + 1 (replies, IMU and error frames; a
motor that stopped answering stays silent) go out at once: lockstep, for a
firmware run with a wall tick long enough for them (omnileap-fw --tick-us).
Every frame the firmware sends is compared with the recording's; the count of
those that differ is reported at the end (exit 1 if any).
  --slcan-pty             five emulated SLCAN adapters on ptys: prints "slcan BUS PATH" for
                          each, then "ready"; give the paths to omnileap-fw --slcan
  --can IF0,...,IF4       SocketCAN interfaces of buses 0..4

bus: put the recorded frames of one side onto SocketCAN interfaces or SLCAN
adapters (log bus b -> the b-th name) at the recorded timing, like canplayer:
each frame at an absolute deadline (no catch-up bursts), the lateness against
the deadlines measured and reported (max, mean, median, p99, and the drift:
the median lateness of the last 1000 wake-ups minus that of the first 1000).
  --side S                fw (default: the frames the firmware sent, to drive a robot or
                          omnileap-robot-emu), robot (the replies, IMU and error frames, to
                          drive a firmware), all
  --bus B,...             only these buses;  --id HEX,...  only these IDs (e.g. 001,100)
  --speed X               X times the recorded speed (0.01..100, default 1)
  --loop N                play N times (default 1; 0 = until Ctrl-C)

Exit status: 0 fw: the firmware's output matches; robot: every frame it sent matched;
bus: every frame sent. 1 a difference, a frame refused, a bus that cannot be opened,
or a log that cannot be read. 2 bad usage or a log this build cannot replay (another
config).
)";

[[noreturn]] void usage(const char* fmt, const std::string& a) {
  std::fprintf(stderr, "omnileap-replay: ");
  std::fprintf(stderr, fmt, a.c_str());
  std::fprintf(stderr, " (try --help)\n");
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::fputs(kUsage, stdout);
      return 0;
    }
  if (argc < 2) usage("%sgive a mode: fw, bus or robot", "");
  const std::string mode = argv[1];
  if (mode != "fw" && mode != "robot" && mode != "bus") usage("unknown mode '%s' (fw, bus or robot)", mode);
  const bool robot = mode == "robot", onbus = mode == "bus";
  RobotReplayOptions ro;
  BusReplayOptions bo;
  std::string log;
  LoadOptions lo;
  FwReplayOptions fo;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage("%s needs a value", a);
      return argv[++i];
    };
    auto whole = [&](long long lo_v, long long hi_v) {
      const std::string v = value();
      long long n = 0;
      if (omnileap::platform::parseWhole(v.c_str(), lo_v, hi_v, n) != omnileap::platform::NumError::kOk)
        usage("%s", a + " " + v + ": expected a whole number in " + std::to_string(lo_v) + ".." + std::to_string(hi_v));
      return n;
    };
    std::string err;
    if (a == "--tolerance") {
      fo.tolerance = true;
    } else if (a == "--tol") {
      fo.tolerance = true;
      if (!parseTolerances(value(), fo.tol, err)) usage("--tol %s", err);
    } else if (a == "--context") {
      fo.context = int(whole(0, 1000));
    } else if (a == "--map") {
      if (!parseBusMap(value(), lo.map, err)) usage("--map %s", err);
    } else if (a == "--tick") {
      lo.tick_us = whole(1, 1000000);
    } else if (a == "--program") {
      fo.program = value();
      fo.program_set = true;
    } else if (a == "--dwell") {
      const std::string v = value();
      double d = 0;
      if (omnileap::platform::parseReal(v.c_str(), 0.0, 60.0, d) != omnileap::platform::NumError::kOk)
        usage("%s", "--dwell " + v + ": expected seconds in 0..60");
      fo.dwell = d;
    } else if (a == "--repeat") {
      fo.repeat = 1;
    } else if (a == "--startup-hold") {
      fo.startup_hold = int(whole(1, 100000));
    } else if (onbus && a == "--can") {
      bo.can = value();
    } else if (onbus && a == "--slcan") {
      bo.slcan = value();
    } else if (onbus && a == "--side") {
      bo.side = value();
      if (bo.side != "fw" && bo.side != "robot" && bo.side != "all") usage("--side %s: expected fw, robot or all", bo.side);
    } else if (onbus && (a == "--bus" || a == "--id")) {
      const std::string v = value();
      for (const std::string& item : splitCommaList(v)) {
        char* end = nullptr;
        const unsigned long x = std::strtoul(item.c_str(), &end, a == "--bus" ? 10 : 16);
        const bool ok = !item.empty() && end && *end == '\0' && (a == "--bus" ? x < 5 : x <= 0x1FFFFFFFul);
        if (!ok) usage("%s", a + " '" + item + "': expected " + (a == "--bus" ? "a bus 0..4" : "a hex CAN ID (e.g. 001)"));
        if (a == "--bus") bo.buses.insert(int(x));
        else bo.ids.insert(uint32_t(x));
      }
    } else if (onbus && a == "--speed") {
      const std::string v = value();
      double d = 0;
      if (omnileap::platform::parseReal(v.c_str(), 0.01, 100.0, d) != omnileap::platform::NumError::kOk)
        usage("%s", "--speed " + v + ": expected a factor in 0.01..100");
      bo.speed = d;
    } else if (onbus && a == "--loop") {
      bo.loops = whole(0, 1000000);
    } else if (robot && a == "--slcan-pty") {
      ro.slcan_pty = true;
    } else if (robot && a == "--can") {
      ro.can = value();
    } else if (a.size() > 1 && a[0] == '-' && a != "-") {
      usage("unknown option '%s'", a);
    } else if (log.empty()) {
      log = a;
    } else {
      usage("one LOG only ('%s' is a second one)", a);
    }
  }
  if (log.empty()) usage("%s needs a LOG (a file, or - for stdin)", mode);
  if (robot && ro.slcan_pty == !ro.can.empty()) usage("%s: choose one of --slcan-pty or --can IF0,...,IF4", mode);
  if (onbus && bo.can.empty() == bo.slcan.empty()) usage("%s: choose one of --can IF0,...,IF4 or --slcan DEV0,...,DEV4", mode);
  Recording rec;
  std::string err;
  if (!loadRecording(log, lo, rec, err)) {
    std::fprintf(stderr, "omnileap-replay %s: %s\n", mode.c_str(), err.c_str());
    return 1;
  }
  const int rc = robot ? replayAsRobot(rec, ro) : onbus ? replayOntoBus(rec, bo) : replayIntoFirmware(rec, fo);
  std::fflush(stdout);
  return rc;
}
