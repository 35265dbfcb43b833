// The non-real-time side of logging: a thread (pinned to the non-RT core)
// that drains the firmware's lock-free rings into a candump-format traffic
// log and a 1 kHz state CSV. Only this thread touches the disk.
#pragma once

#include <atomic>
#include <cstdio>
#include <string>
#include <thread>

#include "firmware/app/log_ring.hpp"

namespace omnileap::fwtool {

class Logger {
 public:
  // bus_names[b]: interface name written in the candump lines for bus b.
  Logger(fw::LogRings& rings, const std::string (&bus_names)[fw::kLogBusNames]);
  ~Logger();
  // Either path may be empty (that log off). False + err when a file cannot be opened.
  bool open(const std::string& can_path, const std::string& csv_path, std::string& err);
  // Starts the thread; cpu < 0: not pinned. Returns a warning ("" if none).
  std::string start(int cpu);
  // Drains what is left and closes the files.
  void stop();
  uint64_t framesWritten() const { return frames_; }
  uint64_t rowsWritten() const { return rows_; }

 private:
  void run();
  bool drainOnce();

  fw::LogRings& rings_;
  std::string names_[fw::kLogBusNames];
  FILE* can_ = nullptr;
  FILE* csv_ = nullptr;
  std::thread th_;
  std::atomic<bool> stop_{false};
  uint64_t frames_ = 0, rows_ = 0;
};

}  // namespace omnileap::fwtool
