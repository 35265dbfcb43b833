// Shared benchmark harness: every benchmark binary in tests/bench/<name>/
// uses it, so that all of them take the same options and write the same
// JSON fragment, which tests/bench/run_bench.sh merges into
// build/bench/{control,drivers,sim}.json.
//
//   <bench> [--out FILE] [--count N]     time every stage, print a table,
//                                        write {"file": F, "stages": {...}}
//   <bench> --list-instr                 names of stages with a callgrind figure
//   <bench> --instr STAGE --reps N       run STAGE N times and nothing else
//                                        (run_bench.sh runs this under
//                                        callgrind with N = 0 and N = R and
//                                        divides the difference by R)
//
// Timing: each call is timed on its own with clock_gettime(CLOCK_MONOTONIC)
// (vDSO, ~20 ns); the clock's own cost, measured at start, is subtracted.
// Very short calls (< ~200 ns) should be timed in batches (time_batch).
#pragma once

#include <time.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace bench {

inline int64_t nowNs() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

struct Stats {
  double median_ns = 0, p99_ns = 0, max_ns = 0, min_ns = 0, mean_ns = 0;
  size_t samples = 0;
};

inline Stats summarize(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto q = [&](double p) { return v[std::min(v.size() - 1, size_t(p * double(v.size() - 1) + 0.5))]; };
  s.median_ns = q(0.5);
  s.p99_ns = q(0.99);
  s.max_ns = v.back();
  s.min_ns = v.front();
  double sum = 0;
  for (double x : v) sum += x;
  s.mean_ns = sum / double(v.size());
  s.samples = v.size();
  return s;
}

inline double clockOverheadNs() {
  std::vector<double> d;
  for (int i = 0; i < 20000; ++i) {
    const int64_t a = nowNs();
    const int64_t b = nowNs();
    d.push_back(double(b - a));
  }
  return summarize(d).median_ns;
}

// Times fn(i) for i in [0, n), one sample per call.
template <typename Fn>
Stats timeEach(size_t n, Fn&& fn) {
  static const double overhead = clockOverheadNs();
  std::vector<double> d;
  d.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const int64_t a = nowNs();
    fn(i);
    const int64_t b = nowNs();
    d.push_back(std::max(0.0, double(b - a) - overhead));
  }
  return summarize(d);
}

// Times batches of `batch` calls; each sample is the per-call mean of one batch.
template <typename Fn>
Stats timeBatched(size_t n_batches, size_t batch, Fn&& fn) {
  std::vector<double> d;
  d.reserve(n_batches);
  size_t i = 0;
  for (size_t b = 0; b < n_batches; ++b) {
    const int64_t t0 = nowNs();
    for (size_t k = 0; k < batch; ++k) fn(i++);
    const int64_t t1 = nowNs();
    d.push_back(double(t1 - t0) / double(batch));
  }
  return summarize(d);
}

// Keeps the optimiser from deleting work whose result is unused.
template <typename T>
inline void doNotOptimize(T const& value) {
  asm volatile("" : : "r,m"(value) : "memory");
}

class Runner {
 public:
  // file: which merged JSON this binary's stages go to ("control", "drivers", "sim").
  Runner(const char* file, int argc, char** argv) : file_(file) {
    for (int i = 1; i < argc; ++i) {
      std::string a = argv[i];
      auto next = [&]() -> std::string {
        if (i + 1 >= argc) { std::fprintf(stderr, "%s needs a value\n", a.c_str()); std::exit(2); }
        return argv[++i];
      };
      if (a == "--out") out_ = next();
      else if (a == "--count") count_ = std::strtoull(next().c_str(), nullptr, 10);
      else if (a == "--instr") instr_ = next();
      else if (a == "--reps") reps_ = std::strtoull(next().c_str(), nullptr, 10);
      else if (a == "--list-instr") list_ = true;
      else if (a == "--help" || a == "-h") {
        std::printf("usage: %s [--out FILE] [--count N] | --list-instr | --instr STAGE --reps N\n", argv[0]);
        std::exit(0);
      } else { std::fprintf(stderr, "unknown option %s (try --help)\n", a.c_str()); std::exit(2); }
    }
  }
  // Number of samples to take (default given by the benchmark, --count overrides).
  size_t count(size_t dflt) const { return count_ ? count_ : dflt; }
  // Mode queries.
  bool listing() const { return list_; }
  bool instrMode() const { return !instr_.empty(); }
  const std::string& instrStage() const { return instr_; }
  size_t reps() const { return reps_; }

  // Registers a stage with a callgrind figure: fn(i) is one call.
  void instrStage(const std::string& name, std::function<void(size_t)> fn) { instr_fns_[name] = std::move(fn); }
  // Runs the --list-instr / --instr modes; returns true when the binary should exit.
  bool handleInstrModes() {
    if (list_) { for (auto& kv : instr_fns_) std::printf("%s\n", kv.first.c_str()); return true; }
    if (instrMode()) {
      auto it = instr_fns_.find(instr_);
      if (it == instr_fns_.end()) { std::fprintf(stderr, "no instr stage %s\n", instr_.c_str()); std::exit(2); }
      for (size_t i = 0; i < reps_; ++i) it->second(i);
      return true;
    }
    return false;
  }

  void record(const std::string& stage, const Stats& s) {
    stats_.push_back({stage, s});
    std::printf("  %-22s median %9.1f ns   p99 %9.1f ns   max %10.1f ns   (%zu samples)\n", stage.c_str(),
                s.median_ns, s.p99_ns, s.max_ns, s.samples);
    std::fflush(stdout);
  }
  // Extra scalar values for the JSON (e.g. a real-time factor).
  void recordValue(const std::string& key, double v) {
    values_.push_back({key, v});
    std::printf("  %-22s %.3f\n", key.c_str(), v);
  }

  ~Runner() {
    if (out_.empty() || list_ || instrMode()) return;
    FILE* f = std::fopen(out_.c_str(), "w");
    if (!f) { std::perror(out_.c_str()); return; }
    std::fprintf(f, "{\"file\": \"%s\", \"stages\": {", file_.c_str());
    for (size_t i = 0; i < stats_.size(); ++i) {
      const auto& s = stats_[i].second;
      std::fprintf(f, "%s\"%s\": {\"median_ns\": %.1f, \"p99_ns\": %.1f, \"max_ns\": %.1f, \"min_ns\": %.1f, \"samples\": %zu}",
                   i ? ", " : "", stats_[i].first.c_str(), s.median_ns, s.p99_ns, s.max_ns, s.min_ns, s.samples);
    }
    std::fprintf(f, "}, \"values\": {");
    for (size_t i = 0; i < values_.size(); ++i)
      std::fprintf(f, "%s\"%s\": %.6g", i ? ", " : "", values_[i].first.c_str(), values_[i].second);
    std::fprintf(f, "}}\n");
    std::fclose(f);
  }

 private:
  std::string file_, out_, instr_;
  size_t count_ = 0, reps_ = 0;
  bool list_ = false;
  std::map<std::string, std::function<void(size_t)>> instr_fns_;
  std::vector<std::pair<std::string, Stats>> stats_;
  std::vector<std::pair<std::string, double>> values_;
};

}  // namespace bench
