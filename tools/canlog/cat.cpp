// canlog cat: canonical candump log lines, optionally with interfaces renamed.
#include <cstdio>

#include "drivers/canlog/interface_map.hpp"
#include "tools/canlog/subcommands.hpp"

namespace canlog_tool {

using namespace omnileap::canlog;

int runCat(const CommonArgs& a) {
  InterfaceMap map;
  for (const std::string& m : a.maps) {
    const InterfaceMap::AddError e = map.add(m.c_str());
    if (e != InterfaceMap::AddError::kOk) {
      std::fprintf(stderr, "canlog cat: --map %s: %s\n", m.c_str(), InterfaceMap::addErrorMessage(e));
      return 2;
    }
  }
  InputTotals t;
  uint64_t unwritable = 0;
  char buf[kMaxLineLength];
  for (const std::string& path : a.files) {
    const bool ok = readLog(
        path, a.input,
        [&](const LogRecord& rec, const char*, size_t) {
          LogRecord r = rec;
          const bool mapped = map.apply(r);
          if (a.only_mapped && !map.empty() && !mapped) return;
          const size_t n = formatCandumpLine(r, buf, sizeof buf);
          if (n == 0) {
            ++unwritable;  // cannot happen for a parsed record; counted rather than dropped silently
            return;
          }
          buf[n] = '\n';
          std::fwrite(buf, 1, n + 1, stdout);
        },
        [&](const char* line, size_t len) {
          if (a.drop_comments) return;
          std::fwrite(line, 1, len, stdout);
          std::fputc('\n', stdout);
        },
        t);
    if (!ok && (t.stopped || t.open_failed)) break;
  }
  std::fflush(stdout);
  if (t.errors || unwritable)
    std::fprintf(stderr, "canlog cat: %llu frames, %llu comments, %llu malformed lines%s\n",
                 (unsigned long long)t.records, (unsigned long long)t.comments, (unsigned long long)t.errors,
                 t.stopped ? " (stopped at the first)" : "");
  if (unwritable) {
    std::fprintf(stderr, "canlog cat: %llu records could not be written\n", (unsigned long long)unwritable);
    return 1;
  }
  return exitStatus(t);
}

}  // namespace canlog_tool
