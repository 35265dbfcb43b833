// The verdict part of the --timing report (hil/timing/timing_verdict.hpp has
// the rule): each stage's code worst case from the --code-instr profile,
// turned into time at the instruction rate measured in this run; every
// overrun attributed to the code or the machine; the machine's floor
// (probe, clock_nanosleep wake-up: median / p99 / max); the exit status.
#pragma once

#include <cstdio>

#include "code_profile.hpp"
#include "hil/timing/pmu.hpp"
#include "recorder.hpp"
#include "timing_report.hpp"

namespace omnileap::fwsim {

// Fills r.v and the stages' code fields from the recorder's samples (after
// Recorder::fillReport). prof null: r.v stays "unmeasured".
void fillVerdict(TimingReport& r, const Recorder& rec, const CodeProfile* prof, const hil::timing::PmuStatus& pmu,
                 int64_t period_ns);
void printVerdict(const TimingReport& r);
// The JSON members "verdict", "machine", "code" and "overrun_attribution"
// (each line ending with ",\n"), written inside the report's object.
void writeVerdictJson(const TimingReport& r, FILE* f);

}  // namespace omnileap::fwsim
