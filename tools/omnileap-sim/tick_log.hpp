// The 1 kHz CSV log of a closed-loop run: one line per tick.
#pragma once

#include <cstdio>
#include <string>

#include "hil/closed_loop/closed_loop.hpp"
#include "platform/output_file.hpp"

namespace omnileap::simtool {

class CsvTickLog final : public hil::TickObserver {
 public:
  // Creates the file under a temporary name (platform::OutputFile): false
  // with message() when the path cannot be written, before the run.
  bool open(const std::string& path);
  void onTick(const hil::TickRecord& r) override;
  // Flushes, closes and renames the finished log into place; false with
  // message() when any write failed (the temporary file is removed).
  bool close();
  const char* message() const { return out_.message(); }
  // Added to the model's time (which restarts at every reset), so the log's
  // time axis runs on across resets.
  void setTimeOffset(double t) { offset_ = t; }
  // 1-based column numbers, for the gnuplot scripts.
  static int columnOf(const std::string& name);
  // Wall time spent formatting and writing the log (onTick, close), so the
  // caller can tell the closed loop's own speed from the run's.
  double seconds() const { return seconds_; }

 private:
  platform::OutputFile out_;
  FILE* f_ = nullptr;
  double seconds_ = 0.0;
  double offset_ = 0.0;
};

}  // namespace omnileap::simtool
