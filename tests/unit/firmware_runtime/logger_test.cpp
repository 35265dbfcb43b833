// The logger thread and its files (firmware/runtime/logger, log_file):
// every frame and row is either written or counted as lost, at the place
// it was lost (gap comments that the project's candump reader accepts as
// comments, a lost_before column that adds up to the rows missing), an
// unwritable file is refused when opened, and a FIFO nobody reads never
// keeps stop() from returning (its frames are counted as unwritten).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "drivers/canlog/candump_reader.hpp"
#include "firmware/app/firmware_app.hpp"
#include "firmware/runtime/logger.hpp"
#include "firmware/runtime/run_summary.hpp"
#include "hil/emulator/inproc_robot.hpp"
#include "platform/clock.hpp"

using namespace omnileap;

namespace {

class SteppingClock final : public platform::Clock {
 public:
  explicit SteppingClock(int64_t step_ns) : step_(step_ns) {}
  int64_t now_ns() override { return now_ += step_; }

 private:
  int64_t now_ = 0;
  int64_t step_;
};

const char* const kNames[fw::kLogBusNames] = {"sim0", "sim1", "sim2", "sim3", "sim4"};

struct TmpDir {
  std::string path;
  TmpDir() {
    char t[] = "/tmp/logger_test.XXXXXX";
    path = mkdtemp(t);
  }
  ~TmpDir() { std::system(("rm -rf '" + path + "'").c_str()); }
  std::string file(const char* n) const { return path + "/" + n; }
};

fw::LoggedFrame frame(int i) {
  fw::LoggedFrame f;
  f.t_ns = int64_t(i) * 1000;
  f.bus = int16_t(i % 5);
  f.dir = i % 2 ? 'T' : 'R';
  f.frame.id = uint32_t(0x100 + i % 12);
  f.frame.dlc = 8;
  for (int k = 0; k < 8; ++k) f.frame.data[k] = uint8_t(i + k);
  return f;
}

fw::StateRow row(int64_t tick) {
  fw::StateRow r;
  r.tick = tick;
  r.t = double(tick) * 1e-3;
  for (int i = 0; i < 3; ++i) r.p_est[i] = r.v_est[i] = r.p_ref[i] = 0.0;
  for (int j = 0; j < kNumJoints; ++j) r.q[j] = r.qd[j] = r.tau[j] = r.tau_ff[j] = 0.0;
  return r;
}

long readFd(void* ctx, char* buf, size_t n) { return long(::read(*static_cast<int*>(ctx), buf, n)); }

struct Parsed {
  uint64_t records = 0, comments = 0, errors = 0, lost_in_comments = 0;
  std::string last;  // the last line
  std::vector<uint64_t> lost_at;  // records written before each gap comment
};

// The CAN log through drivers/canlog's reader; the lost counts from the comments.
Parsed parseLog(const std::string& path) {
  Parsed p;
  int fd = ::open(path.c_str(), O_RDONLY);
  EXPECT_GE(fd, 0) << path;
  canlog::CandumpReader r(&readFd, &fd);
  for (;;) {
    const canlog::CandumpReader::Event e = r.next();
    if (e == canlog::CandumpReader::Event::kEnd || e == canlog::CandumpReader::Event::kReadError) break;
    p.last = r.line();
    if (e == canlog::CandumpReader::Event::kRecord) ++p.records;
    if (e == canlog::CandumpReader::Event::kError) ++p.errors;
    if (e == canlog::CandumpReader::Event::kComment) {
      ++p.comments;
      unsigned long long n = 0;
      if (std::sscanf(r.line(), "# lost %llu frames", &n) == 1) {
        p.lost_in_comments += n;
        p.lost_at.push_back(p.records);
      }
    }
  }
  ::close(fd);
  return p;
}

}  // namespace

// A full ring: the frames that did not fit are marked where they were lost,
// and written + marked = pushed.
TEST(FwLogger, FullRingLeavesACountedGapCommentAtTheGap) {
  TmpDir d;
  static fw::LogRings rings;
  fwrt::Logger lg(rings, kNames);
  char err[512];
  ASSERT_TRUE(lg.open(d.file("a.log").c_str(), nullptr, err, sizeof err)) << err;
  // Not started: fill the ring to capacity, overflow by 1000, push 10 more
  // after draining some room; then start and stop.
  const size_t cap = fw::kFrameRingCapacity;
  for (size_t i = 0; i < cap + 1000; ++i) rings.pushFrame(frame(int(i)));
  EXPECT_EQ(rings.frames_dropped.load(), 1000u);
  fw::LoggedFrame f;
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(rings.frames.pop(f));  // 10 places free
  for (int i = 0; i < 10; ++i) rings.pushFrame(frame(i));         // first carries lost_before 1000
  for (int i = 0; i < 7; ++i) rings.pushFrame(frame(i));          // full again: 7 more lost, marked at the end
  char warn[128];
  ASSERT_TRUE(lg.start(-1, warn, sizeof warn)) << warn;
  lg.stop();
  const fwrt::LogCounts c = lg.counts();
  EXPECT_EQ(c.frames_dropped, 1007u);
  EXPECT_EQ(c.frames_unwritten, 0u);
  EXPECT_EQ(c.frames_written, cap);
  EXPECT_EQ(c.frame_gaps, 2u);
  EXPECT_TRUE(c.incomplete());
  const Parsed p = parseLog(d.file("a.log"));
  EXPECT_EQ(p.errors, 0u);
  EXPECT_EQ(p.records, cap);
  EXPECT_EQ(p.lost_in_comments, 1007u);
  ASSERT_EQ(p.lost_at.size(), 2u);
  EXPECT_EQ(p.lost_at[0], cap - 10);  // the gap sits after the frames that were in the ring
  EXPECT_EQ(p.lost_at[1], cap);       // the closing comment after the last frame
  EXPECT_EQ(p.comments, 4u);          // the header line, the two gaps, the end line
  EXPECT_EQ(p.last, "# end of log: 1007 frames lost (marked above)");
}

// Rows carry their tick: the CSV's last column is the count of ticks
// missing just before each row, and those add up to the rows lost.
TEST(FwLogger, CsvLostBeforeColumnAddsUpToTheMissingTicks) {
  TmpDir d;
  static fw::LogRings rings;
  fwrt::Logger lg(rings, kNames);
  char err[512];
  ASSERT_TRUE(lg.open(nullptr, d.file("a.csv").c_str(), err, sizeof err)) << err;
  for (int64_t t : {0, 1, 2, 5, 6, 10}) rings.pushRow(row(t));  // 2 + 3 ticks missing
  char warn[128];
  ASSERT_TRUE(lg.start(-1, warn, sizeof warn));
  lg.stop();
  std::ifstream in(d.file("a.csv"));
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  ASSERT_EQ(line.substr(0, 5), "tick,");
  ASSERT_EQ(line.substr(line.size() - 12), ",lost_before");
  std::vector<long> ticks, lost;
  while (std::getline(in, line)) {
    ticks.push_back(std::stol(line.substr(0, line.find(','))));
    lost.push_back(std::stol(line.substr(line.rfind(',') + 1)));
  }
  EXPECT_EQ(ticks, (std::vector<long>{0, 1, 2, 5, 6, 10}));
  EXPECT_EQ(lost, (std::vector<long>{0, 0, 0, 2, 0, 3}));
  EXPECT_EQ(lg.counts().rows_written, 6u);
  EXPECT_EQ(lg.counts().row_gaps, 2u);
}

// /dev/full: refused when opened (the first line cannot be written), with
// the path and the OS error.
TEST(FwLogger, UnwritableFileIsRefusedAtOpenWithPathAndOsError) {
  static fw::LogRings rings;
  {
    fwrt::Logger lg(rings, kNames);
    char err[512];
    EXPECT_FALSE(lg.open("/dev/full", nullptr, err, sizeof err));
    EXPECT_NE(std::strstr(err, "/dev/full"), nullptr) << err;
    EXPECT_NE(std::strstr(err, std::strerror(ENOSPC)), nullptr) << err;
  }
  {
    fwrt::Logger lg(rings, kNames);
    char err[512];
    EXPECT_FALSE(lg.open(nullptr, "/nonexistent-dir/x.csv", err, sizeof err));
    EXPECT_NE(std::strstr(err, "/nonexistent-dir/x.csv"), nullptr) << err;
    EXPECT_NE(std::strstr(err, std::strerror(ENOENT)), nullptr) << err;
  }
}

// A FIFO whose reader never reads: stop() returns (within kStopBudgetMs;
// not timed here), and every frame is written or counted as unwritten.
// A FIFO with no reader at all is refused at open.
TEST(FwLogger, FifoNobodyReadsDoesNotBlockStopAndEveryFrameIsCounted) {
  TmpDir d;
  const std::string fifo = d.file("f");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  static fw::LogRings rings;
  {
    fwrt::Logger lg(rings, kNames);
    char err[512];
    EXPECT_FALSE(lg.open(fifo.c_str(), nullptr, err, sizeof err));
    EXPECT_NE(std::strstr(err, "no reader"), nullptr) << err;
  }
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);  // open, never read
  ASSERT_GE(reader, 0);
  fwrt::Logger lg(rings, kNames);
  char err[512];
  ASSERT_TRUE(lg.open(fifo.c_str(), nullptr, err, sizeof err)) << err;
  char warn[128];
  ASSERT_TRUE(lg.start(-1, warn, sizeof warn));
  // ~20000 lines of ~45 bytes: far beyond the pipe (64 KiB) and the file buffer (64 KiB).
  const int n = 20000;
  for (int i = 0; i < n; ++i) rings.pushFrame(frame(i));
  lg.stop();
  const fwrt::LogCounts c = lg.counts();
  EXPECT_GT(c.frames_unwritten, 0u);
  EXPECT_EQ(c.frames_written + c.frames_unwritten + c.frames_dropped, uint64_t(n));
  EXPECT_TRUE(c.incomplete());
  // What did get into the pipe is whole lines up to the cut: every frame
  // counted as written is there.
  std::string got;
  char buf[4096];
  for (ssize_t k; (k = ::read(reader, buf, sizeof buf)) > 0;) got.append(buf, size_t(k));
  ::close(reader);
  uint64_t lines = 0;
  for (char ch : got) lines += ch == '\n';
  EXPECT_EQ(lines, c.frames_written + 1);  // + the header comment
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(got.back(), '\n');  // whole lines only: no line cut where the reader stopped
}

// The optional log stage skipped after an overrun makes no row: counted
// (from the scheduler), and an incomplete log is exit status 4 unless
// loss is accepted.
TEST(FwLogger, RowsOfSkippedLogStagesAreCountedAndMakeTheLogIncomplete) {
  static hil::InProcRobot robot;
  static SteppingClock clock(1000000);  // every stage 1 ms: over budget, the log stage skipped
  static fw::LogRings rings;
  TmpDir d;
  fwrt::Logger lg(rings, kNames);
  char err[512];
  ASSERT_TRUE(lg.open(nullptr, d.file("s.csv").c_str(), err, sizeof err)) << err;
  fw::AppConfig cfg;
  cfg.rings = &rings;
  cfg.log_frames = false;
  cfg.overrun_safe = false;  // counted, not a safe state
  static fw::FirmwareApp app(robot.fw_side, clock, cfg);
  int64_t ideal = 0;
  for (int i = 0; i < 10; ++i) {
    ideal = app.tick(ideal);
    robot.emu.tick(1e-3);
  }
  char warn[128];
  ASSERT_TRUE(lg.start(-1, warn, sizeof warn));
  lg.stop();
  EXPECT_EQ(fwrt::reportLogs("test", lg, app, false), fwrt::kExitLogIncomplete);
  const fwrt::LogCounts c = lg.counts();
  EXPECT_EQ(c.rows_written + c.rows_skipped, 10u);
  EXPECT_EQ(c.rows_skipped, 10u);
  EXPECT_EQ(fwrt::reportLogs("test", lg, app, true), 0);  // --log-lossy-ok
}
