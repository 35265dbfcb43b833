// Streaming reader: every line accounted for (records, comments, errors with
// their line numbers), lines split across read chunks, over-long lines, a
// missing final newline, and 1e6 lines through a pipe in constant memory.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

#include "drivers/canlog/candump_reader.hpp"

namespace omnileap::canlog {
namespace {

// Serves a string in pieces of at most `piece` bytes (exercises chunk borders).
struct StringSource {
  std::string s;
  size_t pos = 0, piece = 7;
  static long read(void* ctx, char* buf, size_t n) {
    auto* self = static_cast<StringSource*>(ctx);
    const size_t k = std::min({n, self->piece, self->s.size() - self->pos});
    std::memcpy(buf, self->s.data() + self->pos, k);
    self->pos += k;
    return long(k);
  }
};

long readFd(void* ctx, char* buf, size_t n) { return long(::read(*static_cast<int*>(ctx), buf, n)); }

TEST(CandumpReader, AccountsForEveryLine) {
  StringSource src;
  src.s =
      "# a comment\n"
      "(1.000000) can0 001#0102\n"
      "(1.000001) can0 00G#0102\n"   // line 3: bad id
      "\n"                           // line 4: empty = comment
      "(1.000002) can1 12345678#R\n"
      "(1.000003) can0 123#1\n"      // line 6: bad data
      "(1.000004) can0 002#03";      // no final newline
  CandumpReader rd(&StringSource::read, &src);
  using E = CandumpReader::Event;
  EXPECT_EQ(rd.next(), E::kComment);
  EXPECT_STREQ(rd.line(), "# a comment");
  EXPECT_EQ(rd.next(), E::kRecord);
  EXPECT_EQ(rd.record().frame.id, 1u);
  EXPECT_EQ(rd.lineNumber(), 2u);
  EXPECT_EQ(rd.next(), E::kError);
  EXPECT_EQ(rd.lineNumber(), 3u);
  EXPECT_EQ(rd.error(), ParseError::kBadId);
  EXPECT_EQ(rd.errorColumn(), 18u);
  EXPECT_EQ(rd.next(), E::kComment);
  EXPECT_EQ(rd.next(), E::kRecord);
  EXPECT_TRUE(rd.record().frame.rtr);
  EXPECT_EQ(rd.next(), E::kError);
  EXPECT_EQ(rd.lineNumber(), 6u);
  EXPECT_EQ(rd.error(), ParseError::kBadData);
  EXPECT_EQ(rd.next(), E::kRecord);
  EXPECT_EQ(rd.record().frame.data[0], 3);
  EXPECT_EQ(rd.lineNumber(), 7u);
  EXPECT_EQ(rd.next(), E::kEnd);
  EXPECT_EQ(rd.next(), E::kEnd);
  EXPECT_EQ(rd.records(), 3u);
  EXPECT_EQ(rd.comments(), 2u);
  EXPECT_EQ(rd.errors(), 2u);
}

TEST(CandumpReader, OverLongLineIsReportedAndReadingContinues) {
  StringSource src;
  src.piece = 1000;
  src.s = "(1.000000) can0 001#01\n" + std::string(3000, 'x') + "\n(1.000001) can0 002#02\n";
  CandumpReader rd(&StringSource::read, &src);
  using E = CandumpReader::Event;
  EXPECT_EQ(rd.next(), E::kRecord);
  EXPECT_EQ(rd.next(), E::kError);
  EXPECT_EQ(rd.error(), ParseError::kLineTooLong);
  EXPECT_EQ(rd.lineNumber(), 2u);
  EXPECT_EQ(rd.lineLength(), CandumpReader::kLineCapacity);
  EXPECT_EQ(rd.next(), E::kRecord);
  EXPECT_EQ(rd.record().frame.id, 2u);
  EXPECT_EQ(rd.lineNumber(), 3u);
  EXPECT_EQ(rd.next(), E::kEnd);
}

TEST(CandumpReader, ReadErrorIsReported) {
  auto failing = [](void*, char*, size_t) -> long { return -1; };
  CandumpReader rd(failing, nullptr);
  EXPECT_EQ(rd.next(), CandumpReader::Event::kReadError);
}

long maxRssKb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

TEST(CandumpReader, MillionLinesThroughAPipeInConstantMemory) {
  constexpr long kLines = 1000000;
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  // Writer: ~40 MB of log generated on the fly, every 1000th line malformed.
  std::thread writer([&] {
    char line[96];
    std::string block;
    for (long k = 0; k < kLines; ++k) {
      const int n = (k % 1000 == 999)
                        ? std::snprintf(line, sizeof line, "(%010ld.%06ld) can%ld 12#34\n", k / 1000, k % 1000000, k % 4)
                        : std::snprintf(line, sizeof line, "(%010ld.%06ld) can%ld %03lX#%016lX\n", k / 1000,
                                        k % 1000000, k % 4, k % 0x800, k);
      block.append(line, size_t(n));
      if (block.size() > 60000 || k + 1 == kLines) {
        size_t off = 0;
        while (off < block.size()) {
          const ssize_t w = ::write(fds[1], block.data() + off, block.size() - off);
          if (w <= 0) break;
          off += size_t(w);
        }
        block.clear();
      }
    }
    ::close(fds[1]);
  });
  const long rss_before = maxRssKb();
  CandumpReader rd(&readFd, &fds[0]);
  long records = 0, errors = 0;
  uint64_t id_sum = 0, data_sum = 0, expect_id = 0, expect_data = 0;
  for (;;) {
    const CandumpReader::Event e = rd.next();
    if (e == CandumpReader::Event::kEnd) break;
    ASSERT_NE(e, CandumpReader::Event::kReadError);
    if (e == CandumpReader::Event::kRecord) {
      ++records;
      id_sum += rd.record().frame.id;
      data_sum += rd.record().frame.data[7];
    } else {
      ASSERT_EQ(e, CandumpReader::Event::kError);
      ASSERT_EQ(rd.error(), ParseError::kBadId);
      ASSERT_EQ(rd.lineNumber() % 1000, 0u);  // line numbers are 1-based: line k+1
      ++errors;
    }
  }
  writer.join();
  ::close(fds[0]);
  for (long k = 0; k < kLines; ++k)
    if (k % 1000 != 999) {
      expect_id += uint64_t(k % 0x800);
      expect_data += uint64_t(k & 0xFF);
    }
  EXPECT_EQ(records, kLines - kLines / 1000);
  EXPECT_EQ(errors, kLines / 1000);
  EXPECT_EQ(rd.lineNumber(), uint64_t(kLines));
  EXPECT_EQ(id_sum, expect_id);
  EXPECT_EQ(data_sum, expect_data);
  // The reader owns fixed buffers only: well under 16 KiB, and reading ~40 MB
  // did not grow the process (the writer's 60 kB block is the only buffer).
  EXPECT_LT(sizeof(CandumpReader), 16u * 1024u);
  EXPECT_LT(maxRssKb() - rss_before, 2048);
}

}  // namespace
}  // namespace omnileap::canlog
