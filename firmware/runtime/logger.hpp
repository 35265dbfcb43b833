// The non-real-time side of logging: a thread (pinned to the non-RT core)
// that drains the firmware's lock-free rings into a candump-format traffic
// log and a 1 kHz state CSV. Only this thread touches the disk; the control
// thread only pushes into the rings (firmware/app/log_ring.hpp). A plain
// pthread and stdio: no heap, so the runtime library stays allocator-free.
#pragma once

#include <pthread.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdio>

#include "firmware/app/log_ring.hpp"
#include "firmware/runtime/cli.hpp"

namespace omnileap::fwrt {

class Logger {
 public:
  // bus_names[b]: interface name written in the candump lines for bus b; the
  // strings must outlive the Logger (argv, string literals, static storage).
  Logger(fw::LogRings& rings, const char* const (&bus_names)[fw::kLogBusNames]);
  ~Logger();
  Logger(const Logger&) = delete;
  Logger& operator=(const Logger&) = delete;

  // Either path may be null (that log off). False + err when a file cannot be opened.
  bool open(const char* can_path, const char* csv_path, char* err, size_t err_cap);
  // Starts the thread; cpu < 0: not pinned. False + warn: not started, or
  // started but not pinned (then running() is true).
  bool start(int cpu, char* warn, size_t warn_cap);
  bool running() const { return started_; }
  // Drains what is left and closes the files.
  void stop();
  uint64_t framesWritten() const { return frames_; }
  uint64_t rowsWritten() const { return rows_; }

 private:
  static void* entry(void* self);
  void run();
  bool drainOnce();

  fw::LogRings& rings_;
  const char* names_[fw::kLogBusNames];
  FILE* can_ = nullptr;
  FILE* csv_ = nullptr;
  pthread_t th_{};
  bool started_ = false;
  std::atomic<bool> stop_{false};
  uint64_t frames_ = 0, rows_ = 0;
};

// Opens the logs (a file that cannot be written: cli.fail, exit 1) and
// starts the thread on `cpu` (< 0: not pinned); a warning goes to stderr.
void startLogging(const Cli& cli, Logger& logger, const char* can_path, const char* csv_path, int cpu);

}  // namespace omnileap::fwrt
