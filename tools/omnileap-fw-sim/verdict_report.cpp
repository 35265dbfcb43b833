#include "verdict_report.hpp"

#include <cmath>

#include "hil/timing/timing_verdict.hpp"

namespace omnileap::fwsim {

namespace tv = hil::timing;

namespace {
constexpr size_t kJsonOverruns = 200;  // attributed overruns listed one by one in the JSON
double us(int64_t ns) { return double(ns) * 1e-3; }
}  // namespace

void fillVerdict(TimingReport& r, const Recorder& rec, const CodeProfile* prof, const tv::PmuStatus& pmu,
                 int64_t period_ns) {
  VerdictReport& v = r.v;
  v.pmu = pmu.available;
  v.pmu_note = pmu.available ? "PMU available: instructions counted live per stage (perf_event_open)"
                             : std::string("no PMU on this machine (") + pmu.reason +
                                   "): no live counts, the profiled worst case decides the code's share";
  if (!prof) return;
  v.measured = true;
  v.profile = prof->path;
  std::vector<tv::StageCode> code(r.stages.size());
  bool all_known = true;
  for (size_t i = 0; i < r.stages.size(); ++i) {
    StageReport& s = r.stages[i];
    tv::StageCode& c = code[i];
    c.budget_ns = s.budget_ns;
    const CodeProfileRow* row = prof->find(s.name);
    if (row && s.trimmed_mean_ns > 0) {
      s.code_worst_instructions = row->max_instructions;
      s.code_mean_instructions = row->mean_instructions;
      s.ns_per_instruction = double(s.trimmed_mean_ns) / row->mean_instructions;
      c.worst_instructions = row->max_instructions;
      c.ns_per_instruction = s.ns_per_instruction;
      s.code_worst_ns = c.worstNs();
    } else {
      all_known = false;
    }
  }
  const CodeProfileRow* tick = prof->find("tick");
  if (tick && r.tick_trimmed_mean_ns > 0) {
    v.tick_code_worst_instructions = tick->max_instructions;
    v.tick_ns_per_instruction = double(r.tick_trimmed_mean_ns) / tick->mean_instructions;
    v.tick_code_worst_ns = int64_t(double(tick->max_instructions) * v.tick_ns_per_instruction + 0.5);
  }
  const tv::MachineThresholds th = tv::thresholdsFromMedians(r.probe.median, r.wake.median);
  v.probe_threshold_ns = th.probe_ns;
  v.wake_threshold_ns = th.wake_ns;
  v.overruns = rec.overrun_count;
  for (const Recorder::Overrun& o : rec.overruns) {
    StageReport& s = r.stages[size_t(o.stage)];
    const tv::StageCode& c = code[size_t(o.stage)];
    tv::Attribution a;
    if (c.known()) {
      tv::OverrunSample smp;
      smp.stage = o.stage;
      smp.tick = o.tick;
      smp.run_ns = o.run_ns;
      smp.live_instructions = o.live_instructions;
      smp.probe_ns = o.probe_ns;
      smp.wake_ns = o.wake_ns;
      a = tv::attribute(c, th, smp);
    } else {
      a.cause = tv::Cause::kCode;  // no profile of this stage: nothing shows it is not the code
    }
    (a.cause == tv::Cause::kCode ? v.overruns_code : v.overruns_machine)++;
    (a.cause == tv::Cause::kCode ? s.overruns_code : s.overruns_machine)++;
    if (a.probe_stalled) ++v.overruns_probe_stalled;
    if (a.wake_stalled) ++v.overruns_wake_stalled;
    if (v.first.size() < kJsonOverruns) {
      OverrunReport w;
      w.stage = s.name;
      w.cause = tv::causeName(a.cause);
      w.tick = o.tick;
      w.run_ns = o.run_ns;
      w.budget_ns = s.budget_ns;
      w.code_ns = a.code_ns;
      w.live_instructions = o.live_instructions;
      w.probe_ns = o.probe_ns;
      w.wake_ns = o.wake_ns;
      w.probe_stalled = a.probe_stalled;
      w.wake_stalled = a.wake_stalled;
      w.above_profile = a.above_profile;
      v.first.push_back(w);
    }
  }
  // Overruns past the kept samples were not attributed one by one: they
  // count as the code's, so a verdict never rests on unexamined overruns.
  v.overruns_code += v.overruns - (v.overruns_code + v.overruns_machine);
  tv::VerdictInput in;
  in.stages = code.data();
  in.n_stages = all_known ? int(code.size()) : 0;
  in.tick_worst_ns = v.tick_code_worst_ns;
  in.period_ns = period_ns;
  in.code_overruns = v.overruns_code;
  in.machine_overruns = v.overruns_machine;
  in.missed_ticks = r.missed;
  const tv::Verdict verdict = tv::verdictOf(in);
  v.verdict = tv::verdictName(verdict);
  v.exit_code = tv::exitCodeOf(verdict);
}

void printVerdict(const TimingReport& r) {
  const VerdictReport& v = r.v;
  std::printf("machine floor (after every tick, same thread): probe median %.2f / p99 %.2f / max %.2f us; "
              "clock_nanosleep wake-up latency median %.2f / p99 %.2f / max %.2f us\n",
              us(r.probe.median), us(r.probe.p99), us(r.probe.max), us(r.wake.median), us(r.wake.p99),
              us(r.wake.max));
  std::printf("%s\n", v.pmu_note.c_str());
  if (!v.measured) {
    std::printf("verdict: unmeasured (no --code-instr profile: only the wall-clock maxima above)\n");
    return;
  }
  std::printf("code's worst case (profile %s, at the instruction rate measured in this run):\n", v.profile.c_str());
  std::printf("  %-9s %10s %12s %10s %12s %10s %10s %9s %9s\n", "stage", "budget_us", "worst_instr", "ns/instr",
              "code_worst_us", "margin_us", "fits", "ovr_code", "ovr_mach");
  for (const StageReport& s : r.stages) {
    if (s.code_worst_instructions < 0) {
      std::printf("  %-9s %10.1f %12s   not in the profile\n", s.name.c_str(), us(s.budget_ns), "-");
      continue;
    }
    std::printf("  %-9s %10.1f %12lld %10.3f %12.2f %10.1f %10s %9llu %9llu\n", s.name.c_str(), us(s.budget_ns),
                (long long)s.code_worst_instructions, s.ns_per_instruction, us(s.code_worst_ns),
                us(s.budget_ns - s.code_worst_ns), s.code_worst_ns <= s.budget_ns ? "yes" : "NO",
                (unsigned long long)s.overruns_code, (unsigned long long)s.overruns_machine);
  }
  std::printf("  %-9s %10.1f %12lld %10.3f %12.2f %10.1f %10s\n", "tick", 1000.0,
              (long long)v.tick_code_worst_instructions, v.tick_ns_per_instruction, us(v.tick_code_worst_ns),
              us(1000000 - v.tick_code_worst_ns), v.tick_code_worst_ns >= 0 && v.tick_code_worst_ns <= 1000000 ? "yes" : "NO");
  std::printf("overruns %llu: code %llu, machine %llu (probe stalled in the same tick %llu, wake-up stalled %llu; "
              "stall = probe > %.1f us or wake-up > %.1f us); missed ticks %llu\n",
              (unsigned long long)v.overruns, (unsigned long long)v.overruns_code,
              (unsigned long long)v.overruns_machine, (unsigned long long)v.overruns_probe_stalled,
              (unsigned long long)v.overruns_wake_stalled, us(v.probe_threshold_ns), us(v.wake_threshold_ns),
              (unsigned long long)r.missed);
  const char* what = v.verdict == "code_fits"         ? "the code fits its budgets and the machine let it"
                     : v.verdict == "machine_limited" ? "the code fits its budgets; the machine does not (every overrun is the machine's)"
                                                      : "the code does NOT fit its budgets";
  std::printf("verdict: %s: %s (exit %d)\n", v.verdict.c_str(), what, v.exit_code);
}

static void summaryJson(FILE* f, const Summary& s) {
  std::fprintf(f, "{\"median_ns\": %lld, \"p99_ns\": %lld, \"max_ns\": %lld, \"samples\": %zu}", (long long)s.median,
               (long long)s.p99, (long long)s.max, s.n);
}

void writeVerdictJson(const TimingReport& r, FILE* f) {
  const VerdictReport& v = r.v;
  std::fprintf(f, "  \"verdict\": \"%s\",\n  \"verdict_exit\": %d,\n", v.verdict.c_str(), v.exit_code);
  std::fprintf(f, "  \"machine\": {\"probe\": ");
  summaryJson(f, r.probe);
  std::fprintf(f, ", \"wakeup\": ");
  summaryJson(f, r.wake);
  std::fprintf(f, ", \"probe_stall_ns\": %lld, \"wakeup_stall_ns\": %lld, \"pmu\": %s, \"pmu_note\": \"%s\"},\n",
               (long long)v.probe_threshold_ns, (long long)v.wake_threshold_ns, v.pmu ? "true" : "false",
               v.pmu_note.c_str());
  std::fprintf(f, "  \"code\": {\"profile\": \"%s\", \"tick_code_worst_instructions\": %lld, "
               "\"tick_ns_per_instruction\": %.4f, \"tick_code_worst_ns\": %lld, \"stages\": {",
               v.profile.c_str(), (long long)v.tick_code_worst_instructions,
               std::isfinite(v.tick_ns_per_instruction) ? v.tick_ns_per_instruction : 0.0,
               (long long)v.tick_code_worst_ns);
  for (size_t i = 0; i < r.stages.size(); ++i) {
    const StageReport& s = r.stages[i];
    std::fprintf(f, "%s\"%s\": {\"budget_ns\": %lld, \"code_worst_instructions\": %lld, \"ns_per_instruction\": %.4f, "
                 "\"code_worst_ns\": %lld, \"live_max_instructions\": %lld, \"overruns_code\": %llu, "
                 "\"overruns_machine\": %llu}",
                 i ? ", " : "", s.name.c_str(), (long long)s.budget_ns, (long long)s.code_worst_instructions,
                 s.ns_per_instruction, (long long)s.code_worst_ns, (long long)s.live_max_instructions,
                 (unsigned long long)s.overruns_code, (unsigned long long)s.overruns_machine);
  }
  std::fprintf(f, "}},\n  \"overrun_attribution\": {\"overruns\": %llu, \"code\": %llu, \"machine\": %llu, "
               "\"probe_stalled\": %llu, \"wakeup_stalled\": %llu, \"missed_ticks\": %llu, \"first\": [",
               (unsigned long long)v.overruns, (unsigned long long)v.overruns_code,
               (unsigned long long)v.overruns_machine, (unsigned long long)v.overruns_probe_stalled,
               (unsigned long long)v.overruns_wake_stalled, (unsigned long long)r.missed);
  for (size_t i = 0; i < v.first.size(); ++i) {
    const OverrunReport& o = v.first[i];
    std::fprintf(f, "%s\n    {\"tick\": %llu, \"stage\": \"%s\", \"cause\": \"%s\", \"run_ns\": %lld, \"budget_ns\": %lld, "
                 "\"code_ns\": %lld, \"live_instructions\": %lld, \"probe_ns\": %lld, \"wakeup_ns\": %lld, "
                 "\"probe_stalled\": %s, \"wakeup_stalled\": %s, \"above_profile\": %s}",
                 i ? "," : "", (unsigned long long)o.tick, o.stage.c_str(), o.cause.c_str(), (long long)o.run_ns,
                 (long long)o.budget_ns, (long long)o.code_ns, (long long)o.live_instructions, (long long)o.probe_ns,
                 (long long)o.wake_ns, o.probe_stalled ? "true" : "false", o.wake_stalled ? "true" : "false",
                 o.above_profile ? "true" : "false");
  }
  std::fprintf(f, "]},\n");
}

}  // namespace omnileap::fwsim
