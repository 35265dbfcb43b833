#include "timing_report.hpp"

#include <algorithm>
#include <cstdio>

namespace omnileap::fwtool {

Summary summarize(std::vector<int64_t>& v) {
  Summary s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto q = [&](double p) {
    // nearest rank: the smallest value with at least p of the samples <= it
    size_t k = size_t(p * double(v.size()) + 0.999999);
    if (k < 1) k = 1;
    if (k > v.size()) k = v.size();
    return v[k - 1];
  };
  s.min = v.front();
  s.median = q(0.5);
  s.p99 = q(0.99);
  s.p999 = q(0.999);
  s.max = v.back();
  return s;
}

static double us(int64_t ns) { return double(ns) * 1e-3; }

void printReport(const TimingReport& r) {
  std::printf("omnileap-fw --timing: %llu ticks, %s, %s, config %s, clock %s\n", (unsigned long long)r.ticks,
              r.mode.c_str(), r.stress ? "other core loaded (--stress)" : "no extra load", r.config.c_str(),
              r.clock.c_str());
  std::printf("%-9s %10s %9s %9s %9s %9s %9s %10s %9s %9s\n", "stage", "budget_us", "min_us", "median_us", "p99_us",
              "p99.9_us", "max_us", "margin_us", "overruns", "runs");
  for (const StageReport& s : r.stages) {
    std::printf("%-9s %10.1f %9.2f %9.2f %9.2f %9.2f %9.2f %10.1f %9llu %9zu%s\n", s.name.c_str(), us(s.budget_ns),
                us(s.s.min), us(s.s.median), us(s.s.p99), us(s.s.p999), us(s.s.max), us(s.budget_ns - s.s.max),
                (unsigned long long)s.overruns, s.s.n, s.optional ? "  (optional)" : "");
  }
  std::printf("%-9s %10s %9.2f %9.2f %9.2f %9.2f %9.2f\n", "tick", "", us(r.tick.min), us(r.tick.median),
              us(r.tick.p99), us(r.tick.p999), us(r.tick.max));
  std::printf("%-9s %10s %9.2f %9.2f %9.2f %9.2f %9.2f   (built-in model step: not a firmware stage)\n", "model", "",
              us(r.model.min), us(r.model.median), us(r.model.p99), us(r.model.p999), us(r.model.max));
  std::printf("control by phase (estimate + plan/VMC/WBC inside JumpController::tick):\n");
  for (const PhaseReport& p : r.control_phases)
    if (p.s.n > 0)
      std::printf("  %-8s entered %5d  ticks %8zu  median %7.2f us  p99 %7.2f us  p99.9 %7.2f us  max %8.2f us\n",
                  p.name.c_str(), p.entries, p.s.n, us(p.s.median), us(p.s.p99), us(p.s.p999), us(p.s.max));
  if (r.paced)
    std::printf("tick jitter (start - ideal start): median %.2f us, p99 %.2f us, p99.9 %.2f us, max %.2f us; missed "
                "ticks %llu\n",
                us(r.jitter.median), us(r.jitter.p99), us(r.jitter.p999), us(r.jitter_max_ns),
                (unsigned long long)r.missed);
  else
    std::printf("tick jitter: not measured back to back (use --paced); missed ticks %llu\n",
                (unsigned long long)r.missed);
  std::printf("jumps issued %d, landings %d; restarts after a safe state %d; "
              "safe at the end: %s\n",
              r.jumps_issued, r.jumps_landed, r.restarts, r.safe ? r.safe_cause.c_str() : "no");
  for (const std::string& c : r.safe_log) std::printf("  restart after: %s\n", c.c_str());
}

static void jsonSummaryFields(FILE* f, const Summary& s) {
  std::fprintf(f, "\"min_ns\": %lld, \"median_ns\": %lld, \"p99_ns\": %lld, \"p999_ns\": %lld, \"max_ns\": %lld",
               (long long)s.min, (long long)s.median, (long long)s.p99, (long long)s.p999, (long long)s.max);
}

bool writeJson(const TimingReport& r, const std::string& path, std::string& err) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) {
    err = "cannot write " + path;
    return false;
  }
  std::fprintf(f, "{\n  \"tool\": \"omnileap-fw --timing\",\n  \"config\": \"%s\",\n  \"mode\": \"%s\",\n",
               r.config.c_str(), r.mode.c_str());
  std::fprintf(f, "  \"clock\": \"%s\",\n  \"stress\": %s,\n  \"ticks\": %llu,\n  \"stages\": {\n", r.clock.c_str(),
               r.stress ? "true" : "false", (unsigned long long)r.ticks);
  for (size_t i = 0; i < r.stages.size(); ++i) {
    const StageReport& s = r.stages[i];
    std::fprintf(f, "    \"%s\": {\"budget_ns\": %lld, ", s.name.c_str(), (long long)s.budget_ns);
    jsonSummaryFields(f, s.s);
    std::fprintf(f, ", \"overruns\": %llu, \"skipped\": %llu, \"runs\": %zu, \"optional\": %s}%s\n",
                 (unsigned long long)s.overruns, (unsigned long long)s.skipped, s.s.n,
                 s.optional ? "true" : "false", i + 1 < r.stages.size() ? "," : "");
  }
  std::fprintf(f, "  },\n  \"tick\": {");
  jsonSummaryFields(f, r.tick);
  std::fprintf(f, ", \"jitter_median_ns\": %lld, \"jitter_p999_ns\": %lld, \"jitter_max_ns\": %lld, \"missed\": %llu},\n",
               (long long)r.jitter.median, (long long)r.jitter.p999, (long long)r.jitter_max_ns,
               (unsigned long long)r.missed);
  std::fprintf(f, "  \"model\": {");
  jsonSummaryFields(f, r.model);
  std::fprintf(f, "},\n  \"control_by_phase\": {");
  bool first = true;
  for (const PhaseReport& p : r.control_phases) {
    if (p.s.n == 0) continue;
    std::fprintf(f, "%s\n    \"%s\": {\"entries\": %d, \"ticks\": %zu, ", first ? "" : ",", p.name.c_str(), p.entries,
                 p.s.n);
    jsonSummaryFields(f, p.s);
    std::fprintf(f, "}");
    first = false;
  }
  std::fprintf(f, "\n  ");
  std::fprintf(f, "},\n  \"jumps_issued\": %d,\n  \"jumps_landed\": %d,\n  \"restarts\": %d,\n  \"safe\": %s,\n  \"warnings\": [",
               r.jumps_issued, r.jumps_landed, r.restarts, r.safe ? "true" : "false");
  for (size_t i = 0; i < r.warnings.size(); ++i) {
    std::string w;
    for (char c : r.warnings[i]) {
      if (c == '"' || c == '\\') w += '\\';
      w += c;
    }
    std::fprintf(f, "%s\"%s\"", i ? ", " : "", w.c_str());
  }
  std::fprintf(f, "]\n}\n");
  const bool ok = std::fclose(f) == 0;
  if (!ok) err = "error writing " + path;
  return ok;
}

std::vector<std::string> overBudget(const TimingReport& r) {
  std::vector<std::string> out;
  for (const StageReport& s : r.stages)
    if (s.s.n > 0 && s.s.max > s.budget_ns) out.push_back(s.name);
  return out;
}

}  // namespace omnileap::fwtool
