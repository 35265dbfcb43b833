// The one strict number parser (platform/parse_number.hpp, behind
// firmware/runtime/cli.hpp) and the jump program's checks where a command
// enters (jump::validateJumpCommand through fw::parseJumpProgram): the
// whole string or nothing, finite, in range; messages with the reason and
// the range before the value, a long value shortened, never the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "control/jump/jump_command.hpp"
#include "firmware/app/jump_program.hpp"
#include "platform/parse_number.hpp"

using namespace omnileap;
using platform::NumError;

TEST(ParseNumber, WholeNumbersAreBaseTenWholeStringsInRange) {
  long long v = -7;
  EXPECT_EQ(platform::parseWhole("42", 0, 100, v), NumError::kOk);
  EXPECT_EQ(v, 42);
  EXPECT_EQ(platform::parseWhole("-1", -1, 1, v), NumError::kOk);
  EXPECT_EQ(v, -1);
  v = 5;
  for (const char* bad : {"1.5", "1e3", "0x10", "12abc", " 3", "3 ", "--3", "nan"})
    EXPECT_EQ(platform::parseWhole(bad, -1000000, 1000000, v), NumError::kNotANumber) << bad;
  EXPECT_EQ(platform::parseWhole("", 0, 10, v), NumError::kEmpty);
  EXPECT_EQ(platform::parseWhole(nullptr, 0, 10, v), NumError::kEmpty);
  EXPECT_EQ(platform::parseWhole("-1", 0, 10, v), NumError::kOutOfRange);
  EXPECT_EQ(platform::parseWhole("99999999999", 0, 2147483647, v), NumError::kOutOfRange);
  EXPECT_EQ(platform::parseWhole("99999999999999999999", 0, 10, v), NumError::kOutOfRange);  // > LLONG_MAX
  EXPECT_EQ(v, 5) << "a refused value leaves the output alone";
}

TEST(ParseNumber, RealsAreFiniteWholeStringsInRange) {
  double x = 0;
  EXPECT_EQ(platform::parseReal("0.25", 0, 1, x), NumError::kOk);
  EXPECT_EQ(x, 0.25);
  EXPECT_EQ(platform::parseReal("-1e3", -1e308, 1e308, x), NumError::kOk);
  EXPECT_EQ(x, -1000.0);
  for (const char* bad : {"nan", "inf", "-inf", "1e309"})
    EXPECT_EQ(platform::parseReal(bad, -1e308, 1e308, x), NumError::kOutOfRange) << bad;
  for (const char* bad : {"1.5x", " 1", "abc", "1,5"})
    EXPECT_EQ(platform::parseReal(bad, -1e308, 1e308, x), NumError::kNotANumber) << bad;
  EXPECT_EQ(platform::parseReal("", 0, 1, x), NumError::kEmpty);
  EXPECT_EQ(platform::parseReal("1.0000001", 0, 1, x), NumError::kOutOfRange);
}

TEST(ParseNumber, MessagesKeepTheReasonAndShortenTheValue) {
  char m[platform::kNumMessageCap];
  EXPECT_STREQ(platform::wholeMessage(m, sizeof m, "--seed", "1.5", 0, 4294967295LL, NumError::kNotANumber),
               "--seed takes a whole number from 0 to 4294967295, not '1.5'");
  EXPECT_STREQ(platform::wholeMessage(m, sizeof m, "--max-iter", "", 0, 10, NumError::kEmpty),
               "--max-iter is empty: it takes a whole number from 0 to 10");
  // A bound of 1e308 prints as 1e+308, not 309 digits.
  EXPECT_STREQ(platform::realMessage(m, sizeof m, "--dwell", "x", 0, 1e308, NumError::kNotANumber),
               "--dwell takes a finite number from 0 to 1e+308, not 'x'");
  const std::string digits(300, '9');
  platform::realMessage(m, sizeof m, "--yaw", digits.c_str(), -360, 360, NumError::kOutOfRange);
  const std::string got = m;
  EXPECT_EQ(got.rfind("--yaw takes a finite number from -360 to 360, not '", 0), 0u) << got;
  EXPECT_NE(got.find("...'"), std::string::npos) << got;
  EXPECT_LT(got.size(), 120u);
}

TEST(JumpCommandCheck, RefusesWhatTheControllerWouldClamp) {
  char why[jump::kJumpCheckCap];
  const double reach = jump::reachAlong(0.0, config::kJump.takeoff_vz);
  EXPECT_TRUE(jump::validateJumpCommand({0.0, 0.15, 0.0}, why, sizeof why)) << why;
  EXPECT_TRUE(jump::validateJumpCommand({0.0, reach, 0.0}, why, sizeof why)) << why;
  // Everything accepted maps without a clamp.
  EXPECT_FALSE(jump::mapJumpCommand({0.0, reach, 0.0}).clamped);
  EXPECT_FALSE(jump::validateJumpCommand({0.0, 15.0, 0.0}, why, sizeof why));
  EXPECT_NE(std::strstr(why, "beyond Table I's reach"), nullptr) << why;
  EXPECT_FALSE(jump::validateJumpCommand({0.0, -0.1, 0.0}, why, sizeof why));
  EXPECT_FALSE(jump::validateJumpCommand({0.0, NAN, 0.0}, why, sizeof why));
  EXPECT_NE(std::strstr(why, "finite"), nullptr) << why;
  EXPECT_FALSE(jump::validateJumpCommand({1e306, 0.1, 0.0}, why, sizeof why));
  EXPECT_NE(std::strstr(why, "-360..360"), nullptr) << why;
  EXPECT_FALSE(jump::validateJumpCommand({0.0, 0.1, 1e306}, why, sizeof why));
  EXPECT_NE(std::strstr(why, "yaw"), nullptr) << why;
}

TEST(JumpProgramText, RefusesBeyondReachNonFiniteAndEmpty) {
  fw::JumpProgram p;
  char err[320];
  EXPECT_TRUE(fw::parseJumpProgram("0:0.15,90:0.1:20,-45:0.1", p, err, sizeof err)) << err;
  EXPECT_EQ(p.size, 3);
  struct Bad {
    const char* text;
    const char* reason;
  };
  for (const Bad& b : {Bad{"0:15", "jump 1 (\"0:15\"): 15 m at 0.0 deg is beyond Table I's reach"},
                       Bad{"0:1e308", "beyond Table I's reach"}, Bad{"0:0.1:1e308", "yaw"},
                       Bad{"1e308:0.1", "outside -360..360"}, Bad{"0:0.1,0:nan", "jump 2"},
                       Bad{"0:inf", "finite numbers"}, Bad{"", "empty jump program"}, Bad{"0:0.1,", "jump 2"},
                       Bad{"0:0.1:5:5", "expected direction_deg"}, Bad{"0:0.1x", "expected"},
                       Bad{" 0:0.1", "expected"}, Bad{"0:-0.1", "must be >= 0"}}) {
    EXPECT_FALSE(fw::parseJumpProgram(b.text, p, err, sizeof err)) << b.text;
    EXPECT_NE(std::strstr(err, b.reason), nullptr) << b.text << ": " << err;
  }
}
