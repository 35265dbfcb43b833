#include "timing_report.hpp"

#include "verdict_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace omnileap::fwsim {

int64_t histEdge(int i) {
  if (i < 0) return 0;
  return int64_t(std::llround(100.0 * std::pow(2.0, double(i) / 4.0)));
}

int histBin(int64_t ns) {
  for (int i = 0; i < kHistBins - 1; ++i)
    if (ns < histEdge(i)) return i;
  return kHistBins - 1;
}

Summary summarize(std::vector<int64_t>& v, Histogram* h) {
  Summary s;
  s.n = v.size();
  if (h) *h = Histogram{};
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  if (h) {
    // Sorted: walk the edges once.
    int b = 0;
    for (int64_t x : v) {
      while (b < kHistBins - 1 && x >= histEdge(b)) ++b;
      ++h->count[b];
    }
  }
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
  std::printf("omnileap-fw-sim --timing: %llu ticks, %s, %s, config %s, clock %s\n", (unsigned long long)r.ticks,
              r.mode.c_str(), r.stress ? "other core loaded (--stress)" : "no extra load", r.config.c_str(),
              r.clock.c_str());
  if (!r.placement.empty()) std::printf("placement: %s\n", r.placement.c_str());
  if (!r.throttle.empty()) std::printf("%s\n", r.throttle.c_str());
  std::printf("%-9s %10s %9s %9s %9s %9s %9s %10s %9s %9s %9s\n", "stage", "budget_us", "min_us", "median_us",
              "p99_us", "p99.9_us", "max_us", "margin_us", "overruns", "runs", "max@tick");
  for (const StageReport& s : r.stages) {
    std::printf("%-9s %10.1f %9.2f %9.2f %9.2f %9.2f %9.2f %10.1f %9llu %9zu %9lld%s\n", s.name.c_str(),
                us(s.budget_ns), us(s.s.min), us(s.s.median), us(s.s.p99), us(s.s.p999), us(s.s.max),
                us(s.budget_ns - s.s.max), (unsigned long long)s.overruns, s.s.n, (long long)s.max_tick,
                s.optional ? "  (optional)" : "");
  }
  std::printf("%-9s %10s %9.2f %9.2f %9.2f %9.2f %9.2f %10s %9s %9zu %9lld\n", "tick", "", us(r.tick.min),
              us(r.tick.median), us(r.tick.p99), us(r.tick.p999), us(r.tick.max), "", "", r.tick.n,
              (long long)r.tick_max_tick);
  std::printf("%-9s %10s %9.2f %9.2f %9.2f %9.2f %9.2f %10s %9s %9zu %9lld   (fixed work, not firmware: the "
              "machine's spikes)\n",
              "probe", "", us(r.probe.min), us(r.probe.median), us(r.probe.p99), us(r.probe.p999), us(r.probe.max),
              "", "", r.probe.n, (long long)r.probe_max_tick);
  std::printf("%-9s %10s %9.2f %9.2f %9.2f %9.2f %9.2f   (built-in model step: not a firmware stage)\n", "model", "",
              us(r.model.min), us(r.model.median), us(r.model.p99), us(r.model.p999), us(r.model.max));
  std::printf("machine during the run: control thread preempted %ld times (involuntary switches); CPU steal %.0f ms, "
              "irq %.0f ms\n",
              r.involuntary_switches, r.steal_ms, r.irq_ms);
  static const char* kCtrl[3] = {"estimate", "plan", "control"};
  std::printf("controller stages by phase (median / p99.9 / max, us):\n");
  for (const PhaseReport& p : r.control_phases) {
    if (p.s[0].n == 0 && p.s[2].n == 0) continue;
    std::printf("  %-8s entered %5d  ticks %8zu ", p.name.c_str(), p.entries, p.s[2].n);
    for (int c = 0; c < 3; ++c)
      std::printf(" %s %6.2f/%6.2f/%7.2f", kCtrl[c], us(p.s[c].median), us(p.s[c].p999), us(p.s[c].max));
    std::printf("\n");
  }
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
  printVerdict(r);
}

static void jsonSummaryFields(FILE* f, const Summary& s) {
  std::fprintf(f, "\"min_ns\": %lld, \"median_ns\": %lld, \"p99_ns\": %lld, \"p999_ns\": %lld, \"max_ns\": %lld",
               (long long)s.min, (long long)s.median, (long long)s.p99, (long long)s.p999, (long long)s.max);
}

static std::string jsonEsc(const std::string& in) {
  std::string w;
  for (char c : in) {
    if (c == '"' || c == '\\') w += '\\';
    w += c;
  }
  return w;
}

static void jsonHist(FILE* f, const Histogram& h) {
  std::fprintf(f, "\"hist\": [");
  for (int i = 0; i < kHistBins; ++i) std::fprintf(f, "%s%llu", i ? ", " : "", (unsigned long long)h.count[i]);
  std::fprintf(f, "]");
}

void writeJson(const TimingReport& r, FILE* f) {
  std::fprintf(f, "{\n  \"tool\": \"omnileap-fw-sim --timing\",\n  \"config\": \"%s\",\n  \"mode\": \"%s\",\n",
               r.config.c_str(), r.mode.c_str());
  std::fprintf(f, "  \"clock\": \"%s\",\n  \"stress\": %s,\n  \"ticks\": %llu,\n", r.clock.c_str(),
               r.stress ? "true" : "false", (unsigned long long)r.ticks);
  writeVerdictJson(r, f);
  std::fprintf(f, "  \"stages\": {\n");
  for (size_t i = 0; i < r.stages.size(); ++i) {
    const StageReport& s = r.stages[i];
    std::fprintf(f, "    \"%s\": {\"budget_ns\": %lld, ", s.name.c_str(), (long long)s.budget_ns);
    jsonSummaryFields(f, s.s);
    std::fprintf(f, ", \"overruns\": %llu, \"skipped\": %llu, \"runs\": %zu, \"optional\": %s, \"max_tick\": %lld, ",
                 (unsigned long long)s.overruns, (unsigned long long)s.skipped, s.s.n,
                 s.optional ? "true" : "false", (long long)s.max_tick);
    jsonHist(f, s.hist);
    std::fprintf(f, "}%s\n", i + 1 < r.stages.size() ? "," : "");
  }
  std::fprintf(f, "  },\n  \"tick\": {");
  jsonSummaryFields(f, r.tick);
  std::fprintf(f, ", \"jitter_median_ns\": %lld, \"jitter_p99_ns\": %lld, \"jitter_p999_ns\": %lld, \"jitter_max_ns\": %lld, \"missed\": %llu, \"max_tick\": %lld, ",
               (long long)r.jitter.median, (long long)r.jitter.p99, (long long)r.jitter.p999, (long long)r.jitter_max_ns,
               (unsigned long long)r.missed, (long long)r.tick_max_tick);
  jsonHist(f, r.tick_hist);
  std::fprintf(f, "},\n  \"probe\": {");
  jsonSummaryFields(f, r.probe);
  std::fprintf(f, ", \"max_tick\": %lld, ", (long long)r.probe_max_tick);
  jsonHist(f, r.probe_hist);
  std::fprintf(f, "},\n  \"hist_edges_ns\": [");
  for (int i = 0; i < kHistBins - 1; ++i) std::fprintf(f, "%s%lld", i ? ", " : "", (long long)histEdge(i));
  std::fprintf(f, "],\n  \"placement\": \"%s\",\n  \"throttle\": \"%s\",\n", jsonEsc(r.placement).c_str(),
               jsonEsc(r.throttle).c_str());
  // steal/irq are -1 when /proc/stat cannot be read; never NaN (invalid JSON).
  std::fprintf(f, "  \"involuntary_switches\": %ld,\n  \"steal_ms\": %.1f,\n  \"irq_ms\": %.1f,\n", r.involuntary_switches,
               std::isfinite(r.steal_ms) ? r.steal_ms : -1.0, std::isfinite(r.irq_ms) ? r.irq_ms : -1.0);
  std::fprintf(f, "  \"model\": {");
  jsonSummaryFields(f, r.model);
  std::fprintf(f, "},\n  \"controller_by_phase\": {");
  bool first = true;
  static const char* kCtrl[3] = {"estimate", "plan", "control"};
  for (const PhaseReport& p : r.control_phases) {
    if (p.s[2].n == 0) continue;
    std::fprintf(f, "%s\n    \"%s\": {\"entries\": %d, \"ticks\": %zu", first ? "" : ",", p.name.c_str(), p.entries,
                 p.s[2].n);
    for (int c = 0; c < 3; ++c) {
      std::fprintf(f, ", \"%s\": {", kCtrl[c]);
      jsonSummaryFields(f, p.s[c]);
      std::fprintf(f, "}");
    }
    std::fprintf(f, "}");
    first = false;
  }
  std::fprintf(f, "\n  ");
  std::fprintf(f, "},\n  \"jumps_issued\": %d,\n  \"jumps_landed\": %d,\n  \"restarts\": %d,\n  \"safe\": %s,\n  \"warnings\": [",
               r.jumps_issued, r.jumps_landed, r.restarts, r.safe ? "true" : "false");
  for (size_t i = 0; i < r.warnings.size(); ++i)
    std::fprintf(f, "%s\"%s\"", i ? ", " : "", jsonEsc(r.warnings[i]).c_str());
  std::fprintf(f, "]\n}\n");
}

std::vector<std::string> overBudget(const TimingReport& r) {
  std::vector<std::string> out;
  for (const StageReport& s : r.stages)
    if (s.s.n > 0 && s.s.max > s.budget_ns) out.push_back(s.name);
  return out;
}

}  // namespace omnileap::fwsim
