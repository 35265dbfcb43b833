// canlog stats: frame counts, rates and inter-frame gaps per interface and ID.
// Keeps every gap in memory to report exact medians (a tool, not the loop).
#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "tools/canlog/subcommands.hpp"

namespace canlog_tool {

using namespace omnileap::canlog;

namespace {

struct Series {
  uint64_t frames = 0;
  int64_t first_ns = 0, last_ns = 0;
  std::vector<int64_t> gaps;
  void add(int64_t t) {
    if (frames) gaps.push_back(t - last_ns);
    else first_ns = t;
    last_ns = t;
    ++frames;
  }
};

void printRow(const std::string& iface, const std::string& id, const Series& s) {
  std::vector<int64_t> g = s.gaps;
  std::sort(g.begin(), g.end());
  const double span_s = double(s.last_ns - s.first_ns) * 1e-9;
  char rate[32] = "-", mn[32] = "-", md[32] = "-", mx[32] = "-";
  if (s.frames > 1 && span_s > 0) std::snprintf(rate, sizeof rate, "%.2f", double(s.frames - 1) / span_s);
  if (!g.empty()) {
    // Median of an even count: the mean of the two middle gaps.
    const size_t n = g.size();
    const double med = n % 2 ? double(g[n / 2]) : 0.5 * (double(g[n / 2 - 1]) + double(g[n / 2]));
    std::snprintf(mn, sizeof mn, "%.3f", double(g.front()) * 1e-6);
    std::snprintf(md, sizeof md, "%.3f", med * 1e-6);
    std::snprintf(mx, sizeof mx, "%.3f", double(g.back()) * 1e-6);
  }
  std::printf("%-16s %-9s %10llu %12s %12s %12s %12s\n", iface.c_str(), id.c_str(), (unsigned long long)s.frames, rate,
              mn, md, mx);
}

}  // namespace

int runStats(const CommonArgs& a) {
  // key: interface, then (kind order, id) so standard IDs sort before extended ones.
  std::map<std::string, Series> per_if;
  std::map<std::tuple<std::string, int, uint32_t>, Series> per_id;
  InputTotals t;
  for (const std::string& path : a.files) {
    const bool ok = readLog(
        path, a.input,
        [&](const LogRecord& rec, const char*, size_t) {
          const int kind = rec.frame.error ? 2 : rec.frame.extended ? 1 : 0;
          per_if[rec.ifname].add(rec.frame.timestamp_ns);
          per_id[{rec.ifname, kind, rec.frame.id}].add(rec.frame.timestamp_ns);
        },
        [](const char*, size_t) {}, t);
    if (!ok && (t.stopped || t.open_failed)) break;
  }
  std::printf("%-16s %-9s %10s %12s %12s %12s %12s\n", "interface", "id", "frames", "rate_hz", "gap_min_ms",
              "gap_med_ms", "gap_max_ms");
  for (const auto& kv : per_id) {
    char id[16];
    const int kind = std::get<1>(kv.first);
    const uint32_t v = std::get<2>(kv.first);
    if (kind == 0) std::snprintf(id, sizeof id, "%03X", unsigned(v));
    else if (kind == 1) std::snprintf(id, sizeof id, "%08X", unsigned(v));
    else std::snprintf(id, sizeof id, "%08X", unsigned(v | kCanErrFlag));
    printRow(std::get<0>(kv.first), id, kv.second);
  }
  for (const auto& kv : per_if) printRow(kv.first, "(all)", kv.second);
  std::printf("lines: %llu frames, %llu comments, %llu malformed\n", (unsigned long long)t.records,
              (unsigned long long)t.comments, (unsigned long long)t.errors);
  return exitStatus(t);
}

}  // namespace canlog_tool
