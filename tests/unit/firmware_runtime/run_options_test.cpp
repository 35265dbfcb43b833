// firmware/runtime's command line, shared by omnileap-fw and omnileap-fw-sim:
// bus lists split into fixed storage (too many, empty and too long names
// seen), the shared options consumed with their values (and nothing else),
// range errors exiting 2 with the option named, and the application
// configuration they give (hold, wall tick, overrun policy, logging).
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "firmware/runtime/cli.hpp"
#include "firmware/runtime/run_options.hpp"
#include "omnileap_config.hpp"

using namespace omnileap;

namespace {

struct Argv {
  explicit Argv(std::vector<std::string> a) : s(std::move(a)) {
    for (auto& x : s) p.push_back(x.data());
  }
  int argc() const { return int(p.size()); }
  char** argv() { return p.data(); }
  std::vector<std::string> s;
  std::vector<char*> p;
};

// Every argument after argv[0] through parseRunOption; false at the first not consumed.
bool parseAll(Argv& a, fwrt::RunOptions& o) {
  const fwrt::Cli cli("test", a.argc(), a.argv());
  for (int i = 1; i < a.argc(); ++i)
    if (!fwrt::parseRunOption(cli, i, o)) return false;
  return true;
}

}  // namespace

TEST(FwRuntimeSplitList, KeepsOrderEmptyNamesAndCountsTheRest) {
  fwrt::NameList l;
  fwrt::splitList("can0,,can2", l);
  ASSERT_EQ(l.size, 3);
  EXPECT_STREQ(l.names[0], "can0");
  EXPECT_STREQ(l.names[1], "");
  EXPECT_STREQ(l.names[2], "can2");
  fwrt::splitList("a,b,c,d,e,f,g", l);
  EXPECT_EQ(l.size, 7);  // more than kMax: counted, so the caller can refuse
  EXPECT_STREQ(l.names[fwrt::NameList::kMax - 1], "e");
  EXPECT_FALSE(l.too_long);
  const std::string longest(fwrt::NameList::kNameCap - 1, 'x');
  fwrt::splitList(longest.c_str(), l);
  EXPECT_FALSE(l.too_long);
  EXPECT_EQ(std::strlen(l.names[0]), longest.size());
  fwrt::splitList((longest + "y").c_str(), l);
  EXPECT_TRUE(l.too_long);
}

TEST(FwRuntimeRunOptions, ConsumesSharedOptionsWithTheirValues) {
  Argv a({"x", "--program", "0:0.15", "--repeat", "--dwell", "1.5", "--ticks", "42", "--tick-us", "2000",
          "--no-overrun-safe", "--startup-hold", "7", "--log-can", "f.log", "--log-csv", "", "--priority", "0",
          "--cpu", "0", "--no-rt", "--tsc", "--log-lossy-ok"});
  fwrt::RunOptions o = fwrt::RunOptions::defaults();
  EXPECT_FALSE(o.log_lossy_ok);
  ASSERT_TRUE(parseAll(a, o));
  EXPECT_TRUE(o.log_lossy_ok);
  EXPECT_STREQ(o.program_text, "0:0.15");
  EXPECT_TRUE(o.repeat);
  EXPECT_DOUBLE_EQ(o.dwell, 1.5);
  EXPECT_EQ(o.ticks, 42);
  EXPECT_EQ(o.tick_us, 2000);
  EXPECT_TRUE(o.no_overrun_safe);
  EXPECT_EQ(o.startup_hold, 7);
  EXPECT_STREQ(o.log_can, "f.log");
  EXPECT_EQ(o.log_csv, nullptr);  // an empty value is the option off
  EXPECT_EQ(o.priority, 0);
  EXPECT_EQ(o.cpu, 0);
  EXPECT_TRUE(o.no_rt && o.tsc);
}

TEST(FwRuntimeRunOptions, LeavesOtherOptionsToTheBinary) {
  for (const char* other : {"--sim", "--can", "--timing", "--bogus"}) {
    Argv a({"x", other});
    fwrt::RunOptions o = fwrt::RunOptions::defaults();
    EXPECT_FALSE(parseAll(a, o)) << other;
  }
  EXPECT_EQ(fwrt::RunOptions::defaults().cpu, config::kTiming.control_cpu);
}

TEST(FwRuntimeRunOptions, BadValuesExit2NamingTheOption) {
  Argv a({"x", "--tick-us", "999"});
  fwrt::RunOptions o;
  EXPECT_EXIT(parseAll(a, o), ::testing::ExitedWithCode(2),
              "^test: --tick-us takes a whole number from 1000 to 1000000, not '999' \\(try --help\\)");
  Argv b({"x", "--ticks"});
  EXPECT_EXIT(parseAll(b, o), ::testing::ExitedWithCode(2), "--ticks needs a value");
}

TEST(FwRuntimeRunOptions, AppConfigFollowsTheOptions) {
  Argv a({"x"});
  const fwrt::Cli cli("test", a.argc(), a.argv());
  fwrt::RunOptions o = fwrt::RunOptions::defaults();
  fw::JumpProgram p;
  static fw::LogRings storage;  // ~1.5 MB: static, as in the binaries
  fw::LogRings* rings = &storage;
  fw::AppConfig c = fwrt::appConfig(cli, o, p, rings, 0);
  EXPECT_EQ(c.startup.hold_ticks, config::kStartup.hold_ticks);
  EXPECT_EQ(c.wall_period_ns, config::kTiming.period_ns);
  EXPECT_TRUE(c.overrun_safe);
  EXPECT_EQ(c.rings, nullptr);  // no log asked for: no rings
  c = fwrt::appConfig(cli, o, p, rings, 5);
  EXPECT_EQ(c.startup.hold_ticks, 5);
  o.startup_hold = 9;
  o.tick_us = 4000;
  o.no_overrun_safe = true;
  o.log_csv = "x.csv";
  c = fwrt::appConfig(cli, o, p, rings, 5);
  EXPECT_EQ(c.startup.hold_ticks, 9);
  EXPECT_EQ(c.wall_period_ns, 4000000);
  EXPECT_FALSE(c.overrun_safe);
  EXPECT_EQ(c.rings, rings);
  EXPECT_FALSE(c.log_frames);
  EXPECT_TRUE(c.log_rows);
}

TEST(FwRuntimeRunOptions, ProgramTakesRepeatAndDwell) {
  Argv a({"x"});
  const fwrt::Cli cli("test", a.argc(), a.argv());
  fwrt::RunOptions o = fwrt::RunOptions::defaults();
  o.program_text = "0:0.15,90:0.1";
  o.repeat = true;
  o.dwell = 2.0;
  fw::JumpProgram p;
  fwrt::loadProgram(cli, o, p);
  EXPECT_EQ(p.size, 2);
  EXPECT_TRUE(p.repeat);
  EXPECT_DOUBLE_EQ(p.dwell_s, 2.0);
  o.program_text = "0:abc";
  EXPECT_EXIT(fwrt::loadProgram(cli, o, p), ::testing::ExitedWithCode(2), "test: --program: .*jump 1");
  // Refused before anything moves, with the reason: beyond the reach, empty.
  o.program_text = "0:15";
  EXPECT_EXIT(fwrt::loadProgram(cli, o, p), ::testing::ExitedWithCode(2),
              "test: --program: jump 1 \\(\"0:15\"\\): 15 m at 0.0 deg is beyond Table I's reach in that direction "
              "\\(0.272 m\\)");
  o.program_text = "";
  EXPECT_EXIT(fwrt::loadProgram(cli, o, p), ::testing::ExitedWithCode(2), "test: --program: empty jump program");
}

TEST(FwRuntimeRunOptions, AnEmptyProgramIsKeptForLoadProgramToRefuse) {
  Argv a({"x", "--program", ""});
  fwrt::RunOptions o = fwrt::RunOptions::defaults();
  ASSERT_TRUE(parseAll(a, o));
  ASSERT_NE(o.program_text, nullptr);
  EXPECT_STREQ(o.program_text, "");
}
