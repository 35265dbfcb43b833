#include "tools/canlog/log_input.hpp"

#include <cerrno>
#include <cstring>

namespace canlog_tool {

using omnileap::canlog::CandumpReader;
using omnileap::canlog::parseErrorMessage;

namespace {

// The first byte that text never holds (control characters other than tab
// and CR, DEL), or -1. Bytes >= 0x80 pass (UTF-8 in a comment).
long nonTextAt(const char* line, size_t len) {
  for (size_t i = 0; i < len; ++i) {
    const unsigned char c = static_cast<unsigned char>(line[i]);
    if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7f) return long(i);
  }
  return -1;
}

// Time going back by more than this is warned about (the printed
// precision of the log's timestamps is 1 us).
constexpr int kMaxTimeWarnings = 5;

long readFile(void* ctx, char* buf, size_t n) {
  FILE* f = static_cast<FILE*>(ctx);
  const size_t k = std::fread(buf, 1, n, f);
  if (k == 0 && std::ferror(f)) return -1;
  return long(k);
}
}  // namespace

bool readLog(const std::string& path, const InputOptions& opt,
             const std::function<void(const omnileap::canlog::LogRecord&, const char*, size_t)>& on_record,
             const std::function<void(const char*, size_t)>& on_comment, InputTotals& totals) {
  const bool is_stdin = path == "-";
  FILE* f = is_stdin ? stdin : std::fopen(path.c_str(), "rb");
  if (!f) {
    std::fprintf(stderr, "canlog: %s: %s\n", path.c_str(), std::strerror(errno));
    totals.open_failed = true;
    return false;
  }
  const std::string name = is_stdin ? "<stdin>" : path;
  CandumpReader rd(&readFile, f);
  bool ok = true;
  uint64_t records = 0, backwards = 0;
  int64_t last_ns = 0;
  for (;;) {
    const CandumpReader::Event e = rd.next();
    if (e == CandumpReader::Event::kEnd) break;
    // A binary file is not a log of comments: the first non-text byte ends
    // the file with its line and column.
    const long bad = e == CandumpReader::Event::kRecord ? -1 : nonTextAt(rd.line(), rd.lineLength());
    if (bad >= 0) {
      ++totals.errors;
      totals.not_text = true;
      std::fprintf(stderr, "%s:%llu:%ld: error: non-text byte 0x%02X: not a candump log (text) file\n", name.c_str(),
                   (unsigned long long)rd.lineNumber(), bad + 1, unsigned(static_cast<unsigned char>(rd.line()[bad])));
      ok = false;
      break;
    }
    if (e == CandumpReader::Event::kReadError) {
      std::fprintf(stderr, "canlog: %s: read error: %s\n", name.c_str(), std::strerror(errno));
      totals.read_failed = true;
      ok = false;
      break;
    }
    if (e == CandumpReader::Event::kRecord) {
      ++totals.records;
      const int64_t t = rd.record().frame.timestamp_ns;
      if (records > 0 && t < last_ns) {
        ++backwards;
        ++totals.time_backwards;
        if (backwards <= uint64_t(kMaxTimeWarnings))
          std::fprintf(stderr, "%s:%llu: warning: time goes back by %.3f ms (non-monotonic timestamps)\n",
                       name.c_str(), (unsigned long long)rd.lineNumber(), double(last_ns - t) * 1e-6);
      }
      last_ns = t;
      ++records;
      on_record(rd.record(), rd.line(), rd.lineLength());
    } else if (e == CandumpReader::Event::kComment) {
      ++totals.comments;
      on_comment(rd.line(), rd.lineLength());
    } else {
      ++totals.errors;
      std::fprintf(stderr, "%s:%llu:%zu: error: %s\n  %.*s\n", name.c_str(), (unsigned long long)rd.lineNumber(),
                   rd.errorColumn() + 1, parseErrorMessage(rd.error()), int(std::min<size_t>(rd.lineLength(), 200)),
                   rd.line());
      if (opt.stop_on_error) {
        totals.stopped = true;
        ok = false;
        break;
      }
    }
  }
  if (!is_stdin) std::fclose(f);
  if (backwards > uint64_t(kMaxTimeWarnings))
    std::fprintf(stderr, "%s: warning: time goes back at %llu lines in all (first %d shown)\n", name.c_str(),
                 (unsigned long long)backwards, kMaxTimeWarnings);
  if (ok && records == 0 && !totals.read_failed) {
    ++totals.errors;
    totals.no_frames = true;
    std::fprintf(stderr, "%s: error: no frame lines (not a candump log, or an empty one)\n", name.c_str());
    ok = false;
  }
  return ok;
}

int exitStatus(const InputTotals& t) {
  // (not_text and no_frames are counted in errors: malformed input, 1)
  if (t.open_failed || t.read_failed) return 2;
  if (t.errors) return 1;
  return 0;
}

}  // namespace canlog_tool
