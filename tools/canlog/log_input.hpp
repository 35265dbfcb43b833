// Reading candump log files for the canlog subcommands: opens FILE or "-"
// (stdin), streams it through canlog::CandumpReader, prints every malformed
// line as "FILE:LINE:COL: error: MESSAGE" (plus the line) on stderr and
// counts it. The caller chooses whether reading stops at the first error.
// A file is refused (an error with its line and column) at its first
// non-text byte, and when it holds no frame line at all; timestamps that go
// back are warned about ("FILE:LINE: warning: time goes back by X ms").
#pragma once

#include <cstdio>
#include <functional>
#include <string>

#include "drivers/canlog/candump_reader.hpp"

namespace canlog_tool {

struct InputOptions {
  bool stop_on_error = false;
};

struct InputTotals {
  uint64_t records = 0, comments = 0, errors = 0;
  uint64_t time_backwards = 0;  // records stamped earlier than the one before (warned)
  bool open_failed = false, read_failed = false, stopped = false;
  bool not_text = false;   // a file held a non-text byte (counted in errors; reading that file stopped)
  bool no_frames = false;  // a file held no frame line (counted in errors)
};

// on_record(record, line) for every frame; on_comment(line) for comments.
// Returns false if the file could not be opened or read, or reading stopped.
bool readLog(const std::string& path, const InputOptions& opt,
             const std::function<void(const omnileap::canlog::LogRecord&, const char*, size_t)>& on_record,
             const std::function<void(const char*, size_t)>& on_comment, InputTotals& totals);

// Exit status for the totals: 0 clean, 1 malformed lines, 2 I/O problems.
int exitStatus(const InputTotals& t);

}  // namespace canlog_tool
