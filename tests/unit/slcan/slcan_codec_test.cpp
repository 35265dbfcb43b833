// SLCAN codec: every PDU kind with exact field widths, formatting, garbage,
// and input split at every byte boundary. Expected lines are written by
// hand from the Lawicel format (t iii L dd.. [ssss] \r).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "drivers/slcan/slcan_codec.hpp"

using namespace omnileap;
using namespace omnileap::slcan;

namespace {

// Feeds s through a parser in chunks of the given sizes (the last chunk
// repeats) and returns one compact description per event.
std::vector<std::string> events(Parser& p, const std::string& s, size_t chunk = 0) {
  std::vector<std::string> out;
  const uint8_t* d = reinterpret_cast<const uint8_t*>(s.data());
  size_t n = s.size();
  auto describe = [&](const Event& ev) {
    char buf[128];
    switch (ev.kind) {
      case EventKind::kNone: return;
      case EventKind::kFrame: {
        std::string x = ev.frame.rtr ? "R" : "D";
        std::snprintf(buf, sizeof(buf), "%s%s:%X:%u:", x.c_str(), ev.frame.extended ? "x" : "s", ev.frame.id,
                      ev.frame.dlc);
        std::string r = buf;
        for (int i = 0; i < (ev.frame.rtr ? 0 : ev.frame.dlc); ++i) {
          std::snprintf(buf, sizeof(buf), "%02X", ev.frame.data[i]);
          r += buf;
        }
        if (ev.has_timestamp) r += "@" + std::to_string(ev.timestamp_ms);
        out.push_back(r);
        return;
      }
      case EventKind::kOk: out.push_back("OK"); return;
      case EventKind::kError: out.push_back("ERR"); return;
      case EventKind::kTxAck: out.push_back(ev.ack_extended ? "ACK-Z" : "ACK-z"); return;
      case EventKind::kStatus:
        std::snprintf(buf, sizeof(buf), "F%02X", ev.status);
        out.push_back(buf);
        return;
      case EventKind::kText: out.push_back(std::string("TEXT:") + ev.text); return;
      case EventKind::kMalformed:
        out.push_back(std::string("BAD(") + malformedName(ev.why) + "):" + ev.text);
        return;
    }
  };
  Event ev;
  while (n > 0) {
    const size_t take = chunk ? std::min(chunk, n) : n;
    size_t left = take;
    while (left > 0 || p.hasPending()) {
      const size_t used = p.feed(d, left, ev);
      d += used;
      left -= used;
      n -= used;
      describe(ev);
      if (used == 0 && ev.kind == EventKind::kNone) break;
    }
  }
  return out;
}

std::vector<std::string> parseAll(const std::string& s, size_t chunk = 0) {
  Parser p;
  return events(p, s, chunk);
}

std::string fmt(const can::CanFrame& f, int ts = -1) {
  char buf[64];
  const size_t n = formatFrame(f, buf, sizeof(buf), ts);
  return std::string(buf, n);
}

can::CanFrame mk(uint32_t id, std::vector<uint8_t> d, bool ext = false, bool rtr = false, uint8_t rtr_len = 0) {
  can::CanFrame f;
  f.id = id;
  f.extended = ext;
  f.rtr = rtr;
  f.dlc = rtr ? rtr_len : uint8_t(d.size());
  for (size_t i = 0; i < d.size(); ++i) f.data[i] = d[i];
  return f;
}

}  // namespace

using V = std::vector<std::string>;

TEST(SlcanParse, EveryFrameKindWithExactWidths) {
  EXPECT_EQ(parseAll("t1238112233445566778\r"), V{"BAD(wrong length for the DLC):t1238112233445566778"});
  EXPECT_EQ(parseAll("t12381122334455667788\r"), V{"Ds:123:8:1122334455667788"});
  EXPECT_EQ(parseAll("t0000\r"), V{"Ds:0:0:"});
  EXPECT_EQ(parseAll("t7FF1AB\r"), V{"Ds:7FF:1:AB"});
  EXPECT_EQ(parseAll("T1FFFFFFF3A0B0C0\r"), V{"Dx:1FFFFFFF:3:A0B0C0"});
  EXPECT_EQ(parseAll("T000000000\r"), V{"Dx:0:0:"});
  EXPECT_EQ(parseAll("r1234\r"), V{"Rs:123:4:"});
  EXPECT_EQ(parseAll("R0ABCDEF08\r"), V{"Rx:ABCDEF0:8:"});
  // Lower-case hex is accepted.
  EXPECT_EQ(parseAll("t7ff2abcd\r"), V{"Ds:7FF:2:ABCD"});
}

TEST(SlcanParse, FieldWidthAndRangeErrors) {
  EXPECT_EQ(parseAll("t12\r"), V{"BAD(wrong length for the DLC):t12"});      // id cut short
  EXPECT_EQ(parseAll("t1231AB0\r"), V{"BAD(wrong length for the DLC):t1231AB0"});  // 3 data digits
  EXPECT_EQ(parseAll("t1239\r"), V{"BAD(DLC not 0-8):t1239"});
  EXPECT_EQ(parseAll("t123A\r"), V{"BAD(DLC not 0-8):t123A"});               // CAN FD style DLC
  EXPECT_EQ(parseAll("t8000\r"), V{"BAD(identifier out of range):t8000"});   // 0x800 > 0x7FF
  EXPECT_EQ(parseAll("T200000000\r"), V{"BAD(identifier out of range):T200000000"});
  EXPECT_EQ(parseAll("t1G30\r"), V{"BAD(non-hex digit):t1G30"});
  EXPECT_EQ(parseAll("t1231XY\r"), V{"BAD(non-hex digit):t1231XY"});
  EXPECT_EQ(parseAll("r123\r"), V{"BAD(wrong length for the DLC):r123"});
  EXPECT_EQ(parseAll("r12300\r"), V{"BAD(wrong length for the DLC):r12300"});  // remote frames carry no data
}

TEST(SlcanParse, TimestampsAreFourHexDigitsOfMilliseconds) {
  EXPECT_EQ(parseAll("t1230EA5F\r"), V{"Ds:123:0:@59999"});       // 0xEA5F = 59999, the last value
  EXPECT_EQ(parseAll("t123211220010\r"), V{"Ds:123:2:1122@16"});  // 0x0010 = 16 ms
  EXPECT_EQ(parseAll("T00000001181FFFF\r"), V{"BAD(timestamp above 0xEA5F):T00000001181FFFF"});
  EXPECT_EQ(parseAll("r7FF00001\r"), V{"Rs:7FF:0:@1"});
  EXPECT_EQ(parseAll("t123000\r"), V{"BAD(wrong length for the DLC):t123000"});  // 3-digit stamp
}

TEST(SlcanParse, AnswersAndStatus) {
  EXPECT_EQ(parseAll("\r"), V{"OK"});
  EXPECT_EQ(parseAll("\a"), V{"ERR"});
  EXPECT_EQ(parseAll("z\rZ\r"), (V{"ACK-z", "ACK-Z"}));
  EXPECT_EQ(parseAll("F00\rFa5\r"), (V{"F00", "FA5"}));
  EXPECT_EQ(parseAll("F0\r"), V{"BAD(wrong length for the DLC):F0"});
  EXPECT_EQ(parseAll("V1013\rNA1B2\rvCANable fw 2.0\r"), (V{"TEXT:V1013", "TEXT:NA1B2", "TEXT:vCANable fw 2.0"}));
  EXPECT_EQ(parseAll("\r\n"), V{"OK"});       // CRLF line ends: the LF adds nothing
  EXPECT_EQ(parseAll("t0000\n"), V{"Ds:0:0:"});  // LF alone also ends a PDU
}

TEST(SlcanParse, GarbageIsReportedAndFramesAfterItSurvive) {
  // An unknown line, then a frame.
  EXPECT_EQ(parseAll("xyz\rt1230\r"), (V{"BAD(unknown line):xyz", "Ds:123:0:"}));
  // Noise with no terminator before a frame: the frame start cuts it off.
  EXPECT_EQ(parseAll("@#%t1230\r"), (V{"BAD(garbage before a frame or BEL):@#%", "Ds:123:0:"}));
  // A frame cut in the middle by the next one: the first is lost, the second kept.
  EXPECT_EQ(parseAll("t12381122t4561AA\r"), (V{"BAD(garbage before a frame or BEL):t12381122", "Ds:456:1:AA"}));
  // BEL in the middle of a line: the line is garbage, then the error answer.
  EXPECT_EQ(parseAll("t12\a\r"), (V{"BAD(garbage before a frame or BEL):t12", "ERR", "OK"}));
  // Binary noise (NUL, 0xFF) is garbage too.
  EXPECT_EQ(parseAll(std::string("\0\xFF", 2) + "\rt0000\r").size(), 2u);
  // Text replies may contain t/T/r/R: no cut inside them.
  EXPECT_EQ(parseAll("vrev T3\r"), V{"TEXT:vrev T3"});
}

TEST(SlcanParse, OverlongLineIsReportedOnceThenParsingResumes) {
  const std::string junk(200, 'x');
  const V ev = parseAll(junk + "\rt0011FF\r");
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].rfind("BAD(line too long):", 0), 0u);
  EXPECT_EQ(ev[1], "Ds:1:1:FF");
}

TEST(SlcanParse, SplitAtEveryByteBoundaryGivesTheSameEvents) {
  const std::string stream =
      "t12381122334455667788\rz\rT1FFFFFFF3A0B0C\r\aF0A\rr1234\rxyz\r@@t0000\rV1013\rt1232ABCD0100\rZ\r\r";
  const V whole = parseAll(stream);
  ASSERT_EQ(whole.size(), 13u);  // 12 PDUs (the 5-data-digit T line is BAD) + the @@ cut off before t0000
  for (size_t k = 0; k <= stream.size(); ++k) {
    Parser p;
    V a = events(p, stream.substr(0, k));
    V b = events(p, stream.substr(k));
    a.insert(a.end(), b.begin(), b.end());
    ASSERT_EQ(a, whole) << "split at byte " << k;
  }
  EXPECT_EQ(parseAll(stream, 1), whole);  // one byte at a time
  EXPECT_EQ(parseAll(stream, 7), whole);
}

TEST(SlcanFormat, ExactLines) {
  EXPECT_EQ(fmt(mk(0x123, {0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88})), "t12381122334455667788\r");
  EXPECT_EQ(fmt(mk(0x0, {})), "t0000\r");
  EXPECT_EQ(fmt(mk(0x7FF, {0xab})), "t7FF1AB\r");  // upper-case hex
  EXPECT_EQ(fmt(mk(0x1FFFFFFF, {0xA0, 0xB0, 0xC0}, true)), "T1FFFFFFF3A0B0C0\r");
  EXPECT_EQ(fmt(mk(0x5, {}, true)), "T000000050\r");
  EXPECT_EQ(fmt(mk(0x123, {}, false, true, 4)), "r1234\r");
  EXPECT_EQ(fmt(mk(0xABCDEF0, {}, true, true, 8)), "R0ABCDEF08\r");
  EXPECT_EQ(fmt(mk(0x123, {0x01}), 16), "t123101" "0010\r");
  EXPECT_EQ(fmt(mk(0x123, {0x01}), 60000), "t123101\r");  // out-of-range stamp: omitted
  // Invalid frames produce nothing.
  EXPECT_EQ(fmt(mk(0x800, {})), "");
  can::CanFrame e = mk(0x40, {});
  e.error = true;
  EXPECT_EQ(fmt(e), "");
  can::CanFrame nine = mk(0x1, {});
  nine.dlc = 9;
  EXPECT_EQ(fmt(nine), "");
  // Too small a buffer: nothing written, 0 returned.
  char small[5];
  EXPECT_EQ(formatFrame(mk(0x1, {}), small, sizeof(small)), 0u);
  char exact[6];
  EXPECT_EQ(formatFrame(mk(0x1, {}), exact, sizeof(exact)), 6u);
}

TEST(SlcanFormat, FormatThenParseRoundTripsEveryDlcAndKind) {
  uint32_t x = 12345;
  auto rnd = [&] { return x = x * 1103515245u + 12345u; };
  for (int i = 0; i < 2000; ++i) {
    can::CanFrame f;
    f.extended = rnd() & 0x100;
    f.rtr = (rnd() & 0x700) == 0;
    f.id = rnd() & (f.extended ? can::kExtIdMask : can::kStdIdMask);
    f.dlc = uint8_t(rnd() % 9);
    if (!f.rtr)
      for (int k = 0; k < f.dlc; ++k) f.data[k] = uint8_t(rnd() >> 8);
    const int ts = (i % 3 == 0) ? int(rnd() % 60000) : -1;
    const std::string line = fmt(f, ts);
    ASSERT_FALSE(line.empty());
    Parser p;
    Event ev;
    const size_t used = p.feed(reinterpret_cast<const uint8_t*>(line.data()), line.size(), ev);
    ASSERT_EQ(used, line.size());
    ASSERT_EQ(ev.kind, EventKind::kFrame) << line;
    EXPECT_TRUE(ev.frame.sameContent(f)) << line;
    EXPECT_EQ(ev.has_timestamp, ts >= 0);
    if (ts >= 0) {
      EXPECT_EQ(ev.timestamp_ms, ts);
    }
  }
}

TEST(SlcanBitrate, LawicelTable) {
  const uint32_t rates[9] = {10000, 20000, 50000, 100000, 125000, 250000, 500000, 800000, 1000000};
  for (int c = 0; c <= 8; ++c) {
    EXPECT_EQ(bitrateCode(rates[c]), c);
    EXPECT_EQ(bitrateOf(c), rates[c]);
    char b[4];
    ASSERT_EQ(formatBitrate(c, b, sizeof(b)), 3u);
    EXPECT_EQ(std::string(b, 3), std::string("S") + char('0' + c) + "\r");
  }
  EXPECT_EQ(bitrateCode(1000000), 8);  // S8 = 1 Mbit/s, the actuator buses
  EXPECT_EQ(bitrateCode(750000), -1);  // CANable's S7 is not the Lawicel S7
  EXPECT_EQ(bitrateOf(9), 0u);
  char b[4];
  EXPECT_EQ(formatBitrate(9, b, sizeof(b)), 0u);
  EXPECT_EQ(formatBitrate(-1, b, sizeof(b)), 0u);
}
