// What the scheduler runs: a table of stages, each row a plain function with
// a context pointer (no std::function, no heap), its rate as a compile-time
// integer divisor of the 1 kHz tick, its budget and its overrun policy.
//
// The firmware declares its stages in ONE constexpr table
// (firmware/app/stage_table.hpp); tickBudgetFits() lets that table
// static_assert that any tick's budgets fit in the period minus a margin.
#pragma once

#include <cstdint>

namespace omnileap::fw {

inline constexpr int kMaxStages = 12;

using StageFn = void (*)(void* ctx);

// What an overrun of a stage does to it (scheduler.hpp has the whole policy).
enum class OverrunPolicy : uint8_t {
  kRequired,   // always runs; K consecutive overruns -> the safe-state callback
  kSkippable,  // skipped for the rest of a tick after any overrun in it
};

// One row of a stage table: everything about a stage in one place, so
// moving a row moves its name, function, rate, budget and policy together.
struct StageDef {
  const char* name;
  StageFn fn;            // called with the context given to Scheduler::addStage(s)
  uint32_t rate_div;     // runs on ticks with (tick % rate_div) == phase; 1 = every tick, 2 = 500 Hz
  uint32_t phase;        // < rate_div; spreads slow stages over ticks
  int64_t budget_ns;     // a run longer than this is an overrun
  OverrunPolicy policy;
  constexpr bool skippable() const { return policy == OverrunPolicy::kSkippable; }
};

// Sum of the budgets of the stages that run on tick t.
template <int N>
constexpr int64_t budgetOfTick(const StageDef (&t)[N], uint32_t tick) {
  int64_t s = 0;
  for (int i = 0; i < N; ++i)
    if (tick % t[i].rate_div == t[i].phase) s += t[i].budget_ns;
  return s;
}

// Least common multiple of the rate divisors: the schedule repeats after it.
template <int N>
constexpr uint32_t hyperperiod(const StageDef (&t)[N]) {
  uint32_t l = 1;
  for (int i = 0; i < N; ++i) {
    uint32_t a = l, b = t[i].rate_div;
    while (b != 0) {
      const uint32_t r = a % b;
      a = b;
      b = r;
    }
    l = l / a * t[i].rate_div;
  }
  return l;
}

// The largest per-tick budget sum over one hyperperiod.
template <int N>
constexpr int64_t worstTickBudget(const StageDef (&t)[N]) {
  int64_t worst = 0;
  const uint32_t h = hyperperiod(t);
  for (uint32_t k = 0; k < h; ++k) {
    const int64_t b = budgetOfTick(t, k);
    if (b > worst) worst = b;
  }
  return worst;
}

// Rates valid: 1 <= rate_div, phase < rate_div, rate_div divides ticks_per_second
// (so every stage has a whole-number rate in Hz), budgets positive, every
// row has a function.
template <int N>
constexpr bool ratesValid(const StageDef (&t)[N], uint32_t ticks_per_second) {
  for (int i = 0; i < N; ++i) {
    if (t[i].fn == nullptr) return false;
    if (t[i].rate_div < 1 || t[i].phase >= t[i].rate_div) return false;
    if (ticks_per_second % t[i].rate_div != 0) return false;
    if (t[i].budget_ns <= 0) return false;
  }
  return N <= kMaxStages;
}

}  // namespace omnileap::fw
