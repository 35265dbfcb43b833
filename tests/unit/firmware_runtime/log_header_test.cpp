// The replay header of the firmware's CAN log (firmware/runtime/log_header,
// Logger::setHeader / setTickStamps / setTickComments): the lines
// omnileap-replay reads are there with the run's values, and every frame's
// tick is recoverable, from its timestamp (tick x period) or from the
// "# tick N" line before it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/runtime/log_header.hpp"
#include "firmware/runtime/logger.hpp"
#include "omnileap_config.hpp"

using namespace omnileap;

namespace {

const char* const kNames[fw::kLogBusNames] = {"sim0", "sim1", "sim2", "sim3", "sim4"};

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

fw::LoggedFrame frameAt(int64_t tick, int64_t t_ns, int bus) {
  fw::LoggedFrame f;
  f.tick = tick;
  f.t_ns = t_ns;
  f.bus = int16_t(bus);
  f.dir = 'T';
  f.frame.id = 0x001;
  f.frame.dlc = 1;
  f.frame.data[0] = uint8_t(tick);
  return f;
}

std::string tmpPath(const char* name) { return std::string("/tmp/log_header_test_") + name + "_" + std::to_string(getpid()); }

// Writes `frames` through a Logger set up by `configure` (header, tick
// mode) and returns the log's lines.
template <class Configure>
std::vector<std::string> logLines(const char* name, Configure configure, std::initializer_list<fw::LoggedFrame> frames) {
  static fw::LogRings rings;
  const std::string path = tmpPath(name);
  {
    fwrt::Logger lg(rings, kNames);
    configure(lg);
    char err[512], warn[128];
    EXPECT_TRUE(lg.open(path.c_str(), nullptr, err, sizeof err)) << err;
    for (const fw::LoggedFrame& f : frames) rings.pushFrame(f);
    EXPECT_TRUE(lg.start(-1, warn, sizeof warn)) << warn;
    lg.stop();
  }
  std::vector<std::string> l = lines(path);
  std::remove(path.c_str());
  return l;
}

}  // namespace

TEST(LogHeader, NamesTheRunTheReplayNeeds) {
  char a0[] = "omnileap-fw-sim", a1[] = "--sim", a2[] = "--program", a3[] = "0:0.15", a4[] = "--dwell", a5[] = "0",
       a6[] = "--log-can", a7[] = "a b.log";
  char* argv[] = {a0, a1, a2, a3, a4, a5, a6, a7};
  const fwrt::Cli cli("omnileap-fw-sim", 8, argv);
  fwrt::RunOptions o = fwrt::RunOptions::defaults();
  for (int i = 1; i < 8; ++i)
    if (!fwrt::parseRunOption(cli, i, o) && i != 1) FAIL() << "option " << argv[i];
  char buf[fwrt::kLogHeaderCap];
  const size_t n = fwrt::formatLogHeader(cli, o, true, 5, buf, sizeof buf);
  const std::string h(buf, n);
  EXPECT_NE(h.find("# omnileap-log: 1\n"), std::string::npos) << h;
  EXPECT_NE(h.find(std::string("# config: ") + config::kConfigName + "\n"), std::string::npos) << h;
  EXPECT_NE(h.find("# command: omnileap-fw-sim --sim --program 0:0.15 --dwell 0 --log-can 'a b.log'\n"),
            std::string::npos) << h;
  EXPECT_NE(h.find("# tick-period-us: 1000\n"), std::string::npos) << h;
  EXPECT_NE(h.find("# tick-time: timestamp\n"), std::string::npos) << h;
  EXPECT_NE(h.find("# program: 0:0.15\n"), std::string::npos) << h;
  EXPECT_NE(h.find("# dwell-s: 0\n"), std::string::npos) << h;
  EXPECT_NE(h.find("# startup-hold: 5\n"), std::string::npos) << h;
  // No --startup-hold and no tool default: the config's hold.
  fwrt::formatLogHeader(cli, o, false, 0, buf, sizeof buf);
  EXPECT_NE(std::string(buf).find("# startup-hold: " + std::to_string(config::kStartup.hold_ticks) + "\n"),
            std::string::npos);
  EXPECT_NE(std::string(buf).find("# tick-time: comment\n"), std::string::npos);
}

TEST(LogHeader, TickStampsPutEveryFrameAtTickTimesPeriod) {
  // Wall times that are nothing like the ticks: only the tick counts.
  const std::vector<std::string> l = logLines(
      "stamps",
      [](fwrt::Logger& lg) {
        lg.setHeader("# omnileap-log: 1\n# program: none\n");
        lg.setTickStamps(1000000);
      },
      {frameAt(0, 777, 0), frameAt(0, 999, 4), frameAt(2, 123456789, 1)});
  ASSERT_EQ(l.size(), 8u);
  EXPECT_EQ(l[1], "# omnileap-log: 1");
  EXPECT_EQ(l[2], "# program: none");
  EXPECT_EQ(l[3], "# buses: sim0=0 sim1=1 sim2=2 sim3=3 sim4=4");
  EXPECT_EQ(l[4], "(0000000000.000000) sim0 001#00 T");
  EXPECT_EQ(l[5], "(0000000000.000000) sim4 001#00 T");
  EXPECT_EQ(l[6], "(0000000000.002000) sim1 001#02 T");
  EXPECT_EQ(l[7], "# end of log: complete");
}

TEST(LogHeader, TickCommentsComeBeforeTheFirstFrameOfEachTick) {
  const std::vector<std::string> l = logLines(
      "comments",
      [](fwrt::Logger& lg) {
        lg.setHeader("# omnileap-log: 1\n");
        lg.setTickComments(true);
      },
      {frameAt(0, 1500000000, 0), frameAt(0, 1500000100, 1), frameAt(3, 1503000050, 0)});
  ASSERT_EQ(l.size(), 9u);
  EXPECT_EQ(l[3], "# tick 0");
  EXPECT_EQ(l[4], "(0000000001.500000) sim0 001#00 T");  // the firmware's own clock
  EXPECT_EQ(l[5], "(0000000001.500000) sim1 001#00 T");
  EXPECT_EQ(l[6], "# tick 3");
  EXPECT_EQ(l[7], "(0000000001.503000) sim0 001#03 T");
  EXPECT_EQ(l[8], "# end of log: complete");
}
