#include "tools/canlog/log_input.hpp"

#include <cerrno>
#include <cstring>

namespace canlog_tool {

using omnileap::canlog::CandumpReader;
using omnileap::canlog::parseErrorMessage;

namespace {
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
  for (;;) {
    const CandumpReader::Event e = rd.next();
    if (e == CandumpReader::Event::kEnd) break;
    if (e == CandumpReader::Event::kReadError) {
      std::fprintf(stderr, "canlog: %s: read error: %s\n", name.c_str(), std::strerror(errno));
      totals.read_failed = true;
      ok = false;
      break;
    }
    if (e == CandumpReader::Event::kRecord) {
      ++totals.records;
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
  return ok;
}

int exitStatus(const InputTotals& t) {
  if (t.open_failed || t.read_failed) return 2;
  if (t.errors) return 1;
  return 0;
}

}  // namespace canlog_tool
