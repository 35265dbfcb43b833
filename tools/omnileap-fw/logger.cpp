#include "logger.hpp"

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include "drivers/canlog/candump_line.hpp"
#include "platform/realtime.hpp"

namespace omnileap::fwtool {

Logger::Logger(fw::LogRings& rings, const std::string (&bus_names)[fw::kLogBusNames]) : rings_(rings) {
  for (int i = 0; i < fw::kLogBusNames; ++i) names_[i] = bus_names[i];
}

Logger::~Logger() { stop(); }

bool Logger::open(const std::string& can_path, const std::string& csv_path, std::string& err) {
  if (!can_path.empty()) {
    can_ = std::fopen(can_path.c_str(), "w");
    if (!can_) {
      err = "cannot write the CAN log " + can_path;
      return false;
    }
  }
  if (!csv_path.empty()) {
    csv_ = std::fopen(csv_path.c_str(), "w");
    if (!csv_) {
      err = "cannot write the CSV " + csv_path;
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

std::string Logger::start(int cpu) {
  th_ = std::thread([this] { run(); });
  if (cpu < 0) return "";
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (pthread_setaffinity_np(th_.native_handle(), sizeof set, &set) != 0)
    return "warning: logger thread not pinned to CPU " + std::to_string(cpu);
  return "";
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
    canlog::setInterface(r, names_[f.bus >= 0 && f.bus < fw::kLogBusNames ? f.bus : 0].c_str());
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
  if (th_.joinable()) {
    stop_.store(true, std::memory_order_release);
    th_.join();
  }
  if (can_) std::fclose(can_);
  if (csv_) std::fclose(csv_);
  can_ = csv_ = nullptr;
}

}  // namespace omnileap::fwtool
