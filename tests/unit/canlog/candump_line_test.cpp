// candump log lines: every frame kind parsed into the fields worked out by
// hand, written back byte for byte, every kind of malformed line with its
// message and column, and interface renaming.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "drivers/canlog/candump_line.hpp"
#include "drivers/canlog/interface_map.hpp"

namespace omnileap::canlog {
namespace {

ParseError parse(const std::string& s, LogRecord& r, size_t* col = nullptr) {
  return parseCandumpLine(s.data(), s.size(), r, col);
}

std::string format(const LogRecord& r) {
  char buf[kMaxLineLength];
  const size_t n = formatCandumpLine(r, buf, sizeof buf);
  return std::string(buf, n);
}

// parse -> write gives the same bytes, and parse of the output is the same record.
void expectRoundTrip(const std::string& line) {
  LogRecord r, r2;
  ASSERT_EQ(parse(line, r), ParseError::kOk) << line;
  const std::string out = format(r);
  EXPECT_EQ(out, line);
  ASSERT_EQ(parse(out, r2), ParseError::kOk);
  EXPECT_TRUE(sameRecord(r, r2)) << line;
}

TEST(CandumpLine, StandardDataFrame) {
  LogRecord r;
  ASSERT_EQ(parse("(1436509052.249713) vcan0 044#2A366C2BBA", r), ParseError::kOk);
  EXPECT_EQ(r.sec, 1436509052u);
  EXPECT_EQ(r.frac, 249713u);
  EXPECT_EQ(r.frac_digits, 6);
  EXPECT_STREQ(r.ifname, "vcan0");
  EXPECT_EQ(r.frame.id, 0x044u);
  EXPECT_FALSE(r.frame.extended);
  EXPECT_FALSE(r.frame.rtr);
  EXPECT_FALSE(r.frame.error);
  ASSERT_EQ(r.frame.dlc, 5);
  const uint8_t d[5] = {0x2A, 0x36, 0x6C, 0x2B, 0xBA};
  EXPECT_EQ(std::memcmp(r.frame.data, d, 5), 0);
  EXPECT_EQ(r.frame.timestamp_ns, 1436509052249713000LL);
  EXPECT_EQ(r.direction, 0);
}

TEST(CandumpLine, EveryKindRoundTrips) {
  for (const char* line : {
           "(1436509052.249713) vcan0 044#2A366C2BBA",     // standard
           "(1436509052.249713) can0 7FF#",               // zero length
           "(1436509052.249713) can0 000#0011223344556677", // 8 bytes
           "(1436509052.249713) can1 12345678#DEADBEEF",   // extended
           "(1436509052.249713) can1 00000001#01",         // extended, small ID keeps 8 digits
           "(1436509052.249713) can0 123#R",               // remote, length 0
           "(1436509052.249713) can0 123#R7",              // remote, length 7
           "(1436509052.249713) can0 1FFFFFFF#R8_9",       // remote extended with len8_dlc
           "(1436509052.249713) can0 2000000C#0030040000000087",  // error frame
           "(1436509052.249713) can0 123#1122334455667788_E",     // len8_dlc
           "(1436509052.249713123) can0 123#11",           // 9-digit fraction (candump -N)
           "(000.000100) can0 123#11",                     // zero-based timestamps (-t z)
           "(1436509052.249713) vcan0 044#2A T",           // tx marker (candump -x)
           "(1436509052.249713) vcan0 044#2A R",           // rx marker
           "(1436509052.249713)  can0 044#2A",             // name right-aligned by candump
           "(1436509052.249713) a-very-long-if16 044#2A",  // 16-character name
       })
    expectRoundTrip(line);
}

TEST(CandumpLine, FieldsOfSpecialKinds) {
  LogRecord r;
  ASSERT_EQ(parse("(0.000001) can0 123#R7", r), ParseError::kOk);
  EXPECT_TRUE(r.frame.rtr);
  EXPECT_EQ(r.frame.dlc, 7);
  EXPECT_EQ(r.frame.timestamp_ns, 1000);
  ASSERT_EQ(parse("(1.000000001) can0 2000000C#0030040000000087", r), ParseError::kOk);
  EXPECT_TRUE(r.frame.error);
  EXPECT_FALSE(r.frame.extended);
  EXPECT_EQ(r.frame.id, 0xCu);  // CAN_ERR_CRTL | CAN_ERR_PROT, flag stripped
  EXPECT_EQ(r.frame.dlc, 8);
  EXPECT_EQ(r.frame.data[1], 0x30);
  EXPECT_EQ(r.frame.timestamp_ns, 1000000001);
  ASSERT_EQ(parse("(1.000000) can0 12345678#DEADBEEF", r), ParseError::kOk);
  EXPECT_TRUE(r.frame.extended);
  EXPECT_EQ(r.frame.id, 0x12345678u);
  ASSERT_EQ(parse("(1.000000) can0 123#1122334455667788_E", r), ParseError::kOk);
  EXPECT_EQ(r.frame.dlc, 8);
  EXPECT_EQ(r.len8_dlc, 14);
  ASSERT_EQ(parse("(1.000000) can0 123#11 T", r), ParseError::kOk);
  EXPECT_EQ(r.direction, 'T');
}

TEST(CandumpLine, NonCanonicalInputIsNormalised) {
  LogRecord r;
  // lower case hex, '.' separators, lower-case r, DOS line end.
  ASSERT_EQ(parse("(1436509052.249713) can0 0ab#de.ad.be.ef\r", r), ParseError::kOk);
  EXPECT_EQ(format(r), "(1436509052.249713) can0 0AB#DEADBEEF");
  ASSERT_EQ(parse("(1436509052.249713) can0 0ab#r3", r), ParseError::kOk);
  EXPECT_EQ(format(r), "(1436509052.249713) can0 0AB#R3");
  // several spaces before the frame (canplayer's sscanf accepts them).
  ASSERT_EQ(parse("(1436509052.249713) can0   0ab#", r), ParseError::kOk);
  EXPECT_EQ(format(r), "(1436509052.249713) can0 0AB#");
}

struct BadLine {
  const char* line;
  ParseError err;
  size_t column;
};

TEST(CandumpLine, EveryErrorKindWithColumn) {
  const BadLine cases[] = {
      {"", ParseError::kComment, 0},
      {"DROPCOUNT: dropped 3 CAN frame(s) on 'can0' socket (total drops 3)", ParseError::kComment, 0},
      {"(abc.000000) can0 123#", ParseError::kBadTimestamp, 1},
      {"(1436509052) can0 123#", ParseError::kBadTimestamp, 11},
      {"(1436509052.249713 can0 123#", ParseError::kBadTimestamp, 18},
      {"(1436509052.2497) can0 123#", ParseError::kBadFraction, 16},
      {"(1436509052.2497130) can0 123#", ParseError::kBadFraction, 19},
      {"(99999999999.000000) can0 123#", ParseError::kTimestampRange, 11},
      {"(1436509052.249713)can0 123#", ParseError::kBadInterface, 19},
      {"(1436509052.249713) can0", ParseError::kBadInterface, 24},
      {"(1436509052.249713) an-interface-name-17 123#", ParseError::kBadInterface, 40},
      {"(1436509052.249713) can0 12#11", ParseError::kBadId, 27},
      {"(1436509052.249713) can0 1234#11", ParseError::kBadId, 29},
      {"(1436509052.249713) can0 12G#11", ParseError::kBadId, 27},
      {"(1436509052.249713) can0 123", ParseError::kBadId, 28},
      {"(1436509052.249713) can0 800#11", ParseError::kIdRange, 25},
      {"(1436509052.249713) can0 40000123#11", ParseError::kIdRange, 25},
      {"(1436509052.249713) can0 123##311", ParseError::kCanFd, 29},
      {"(1436509052.249713) can0 123#1", ParseError::kBadData, 30},
      {"(1436509052.249713) can0 123#1G", ParseError::kBadData, 30},
      {"(1436509052.249713) can0 123#.11", ParseError::kBadData, 29},
      {"(1436509052.249713) can0 123#11..22", ParseError::kBadData, 31},
      {"(1436509052.249713) can0 123#001122334455667788", ParseError::kTooManyBytes, 45},
      {"(1436509052.249713) can0 123#11_9", ParseError::kBadLen8Dlc, 31},
      {"(1436509052.249713) can0 123#1122334455667788_8", ParseError::kBadLen8Dlc, 45},
      {"(1436509052.249713) can0 123#R9", ParseError::kBadRemote, 30},
      {"(1436509052.249713) can0 2000000C#R", ParseError::kBadRemote, 34},
      {"(1436509052.249713) can0 123#R7_9", ParseError::kBadLen8Dlc, 31},
      {"(1436509052.249713) can0 123#11 X", ParseError::kTrailing, 31},
      {"(1436509052.249713) can0 123#11 T extra", ParseError::kTrailing, 31},
      {"(1436509052.249713) can0 123#R7x", ParseError::kTrailing, 31},
  };
  for (const BadLine& c : cases) {
    LogRecord r;
    size_t col = 9999;
    EXPECT_EQ(parse(c.line, r, &col), c.err) << c.line;
    EXPECT_EQ(col, c.column) << c.line;
    EXPECT_GT(std::strlen(parseErrorMessage(c.err)), 5u);
  }
  EXPECT_STREQ(parseErrorMessage(ParseError::kBadFraction), "bad timestamp: fraction must have exactly 6 or 9 digits");
}

TEST(CandumpLine, WriterRefusesUnwritableRecords) {
  LogRecord r;
  ASSERT_EQ(parse("(1.000000) can0 123#11", r), ParseError::kOk);
  char small[10];
  EXPECT_EQ(formatCandumpLine(r, small, sizeof small), 0u);
  LogRecord bad = r;
  bad.frame.dlc = 9;
  EXPECT_EQ(format(bad), "");
  bad = r;
  bad.frac = 1000000;  // 7 digits in a 6-digit field
  EXPECT_EQ(format(bad), "");
  bad = r;
  bad.ifname[0] = '\0';
  EXPECT_EQ(format(bad), "");
  bad = r;
  bad.frame.id = 0x800;  // not a standard ID
  EXPECT_EQ(format(bad), "");
}

TEST(InterfaceMap, RenamesLikeCanplayer) {
  InterfaceMap m;
  EXPECT_EQ(m.add("vcan0=can0"), InterfaceMap::AddError::kOk);
  EXPECT_EQ(m.add("vcan1=can1"), InterfaceMap::AddError::kOk);
  EXPECT_EQ(m.add("vcan2=can1"), InterfaceMap::AddError::kDuplicate);
  EXPECT_EQ(m.add("vcan0"), InterfaceMap::AddError::kSyntax);
  EXPECT_EQ(m.add("=can0"), InterfaceMap::AddError::kSyntax);
  EXPECT_EQ(m.add("a=b c"), InterfaceMap::AddError::kSyntax);
  EXPECT_EQ(m.add("x=an-interface-name-17"), InterfaceMap::AddError::kNameTooLong);
  LogRecord r;
  ASSERT_EQ(parse("(1.000000) can1 123#11", r), ParseError::kOk);
  EXPECT_TRUE(m.apply(r));
  EXPECT_EQ(format(r), "(1.000000) vcan1 123#11");
  ASSERT_EQ(parse("(1.000000) can7 123#11", r), ParseError::kOk);
  EXPECT_FALSE(m.apply(r));
  EXPECT_STREQ(r.ifname, "can7");
  InterfaceMap full;
  for (int k = 0; k < 20; ++k) EXPECT_EQ(full.add(("v" + std::to_string(k) + "=c" + std::to_string(k)).c_str()), InterfaceMap::AddError::kOk);
  EXPECT_EQ(full.add("v20=c20"), InterfaceMap::AddError::kFull);
}

}  // namespace
}  // namespace omnileap::canlog
