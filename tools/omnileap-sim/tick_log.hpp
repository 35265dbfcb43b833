// The 1 kHz CSV log of a closed-loop run: one line per tick.
#pragma once

#include <cstdio>
#include <string>

#include "hil/closed_loop/closed_loop.hpp"

namespace omnileap::simtool {

class CsvTickLog final : public hil::TickObserver {
 public:
  bool open(const std::string& path);
  void onTick(const hil::TickRecord& r) override;
  void close();
  // Added to the model's time (which restarts at every reset), so the log's
  // time axis runs on across resets.
  void setTimeOffset(double t) { offset_ = t; }
  ~CsvTickLog() { close(); }
  // 1-based column numbers, for the gnuplot scripts.
  static int columnOf(const std::string& name);
  // Wall time spent formatting and writing the log (onTick, close), so the
  // caller can tell the closed loop's own speed from the run's.
  double seconds() const { return seconds_; }

 private:
  FILE* f_ = nullptr;
  double seconds_ = 0.0;
  double offset_ = 0.0;
};

}  // namespace omnileap::simtool
