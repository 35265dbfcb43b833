#include "firmware/runtime/logger.hpp"

#include <sched.h>
#include <unistd.h>

#include "drivers/canlog/candump_line.hpp"

namespace omnileap::fwrt {

Logger::Logger(fw::LogRings& rings, const char* const (&bus_names)[fw::kLogBusNames]) : rings_(rings) {
  for (int i = 0; i < fw::kLogBusNames; ++i) names_[i] = bus_names[i] ? bus_names[i] : "";
}

Logger::~Logger() { stop(); }

bool Logger::open(const char* can_path, const char* csv_path, char* err, size_t err_cap) {
  if (can_path) {
    can_ = std::fopen(can_path, "w");
    if (!can_) {
      std::snprintf(err, err_cap, "cannot write the CAN log %s", can_path);
      return false;
    }
  }
  if (csv_path) {
    csv_ = std::fopen(csv_path, "w");
    if (!csv_) {
      std::snprintf(err, err_cap, "cannot write the CSV %s", csv_path);
      return false;
    }
    std::fprintf(csv_, "tick,t,phase,safe,faults,jumps,p_est_x,p_est_y,p_est_z,v_est_x,v_est_y,v_est_z,"
                       "p_ref_x,p_ref_y,p_ref_z");
    for (const char* f : {"q", "qd", "tau", "tau_ff"})
      for (int j = 0; j < kNumJoints; ++j) std::fprintf(csv_, ",%s%d", f, j);
    std::fprintf(csv_, "\n");
  }
  return true;
}

void* Logger::entry(void* self) {
  static_cast<Logger*>(self)->run();
  return nullptr;
}

bool Logger::start(int cpu, char* warn, size_t warn_cap) {
  if (pthread_create(&th_, nullptr, &Logger::entry, this) != 0) {
    std::snprintf(warn, warn_cap, "warning: logger thread not started: no logs written");
    return false;
  }
  started_ = true;
  if (cpu < 0) return true;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(size_t(cpu), &set);
  if (pthread_setaffinity_np(th_, sizeof set, &set) != 0) {
    std::snprintf(warn, warn_cap, "warning: logger thread not pinned to CPU %d", cpu);
    return false;
  }
  return true;
}

bool Logger::drainOnce() {
  bool any = false;
  fw::LoggedFrame f;
  char line[canlog::kMaxLineLength + 1];
  while (rings_.frames.pop(f)) {
    any = true;
    if (!can_) continue;
    canlog::LogRecord r;
    const int64_t ns = f.t_ns < 0 ? 0 : f.t_ns;
    r.sec = uint64_t(ns / 1000000000LL);
    r.frac = uint32_t((ns % 1000000000LL) / 1000);
    r.frac_digits = 6;
    canlog::setInterface(r, names_[f.bus >= 0 && f.bus < fw::kLogBusNames ? f.bus : 0]);
    r.frame = f.frame;
    r.direction = f.dir;
    const size_t n = canlog::formatCandumpLine(r, line, sizeof line);
    if (n > 0) {
      std::fwrite(line, 1, n, can_);
      std::fputc('\n', can_);
      ++frames_;
    }
  }
  fw::StateRow s;
  while (rings_.rows.pop(s)) {
    any = true;
    if (!csv_) continue;
    std::fprintf(csv_, "%lld,%.4f,%d,%d,%u,%d", (long long)s.tick, s.t, s.phase, s.safe, s.faults, s.jumps);
    for (double v : s.p_est) std::fprintf(csv_, ",%.6g", v);
    for (double v : s.v_est) std::fprintf(csv_, ",%.6g", v);
    for (double v : s.p_ref) std::fprintf(csv_, ",%.6g", v);
    for (const double* a : {s.q, s.qd, s.tau, s.tau_ff})
      for (int j = 0; j < kNumJoints; ++j) std::fprintf(csv_, ",%.6g", a[j]);
    std::fputc('\n', csv_);
    ++rows_;
  }
  return any;
}

void Logger::run() {
  while (!stop_.load(std::memory_order_acquire)) {
    if (!drainOnce()) usleep(2000);
  }
  drainOnce();
}

void Logger::stop() {
  if (started_) {
    stop_.store(true, std::memory_order_release);
    pthread_join(th_, nullptr);
    started_ = false;
  }
  if (can_) std::fclose(can_);
  if (csv_) std::fclose(csv_);
  can_ = csv_ = nullptr;
}

void startLogging(const Cli& cli, Logger& logger, const char* can_path, const char* csv_path, int cpu) {
  char msg[256];
  if (!logger.open(can_path, csv_path, msg, sizeof msg)) cli.fail("%s", msg);
  if (!logger.start(cpu, msg, sizeof msg)) std::fprintf(stderr, "%s: %s\n", cli.prog(), msg);
}

}  // namespace omnileap::fwrt
