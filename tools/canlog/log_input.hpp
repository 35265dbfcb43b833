// Reading candump log files for the canlog subcommands: opens FILE or "-"
// (stdin), streams it through canlog::CandumpReader, prints every malformed
// line as "FILE:LINE:COL: error: MESSAGE" (plus the line) on stderr and
// counts it. The caller chooses whether reading stops at the first error.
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
  bool open_failed = false, read_failed = false, stopped = false;
};

// on_record(record, line) for every frame; on_comment(line) for comments.
// Returns false if the file could not be opened or read, or reading stopped.
bool readLog(const std::string& path, const InputOptions& opt,
             const std::function<void(const omnileap::canlog::LogRecord&, const char*, size_t)>& on_record,
             const std::function<void(const char*, size_t)>& on_comment, InputTotals& totals);

// Exit status for the totals: 0 clean, 1 malformed lines, 2 I/O problems.
int exitStatus(const InputTotals& t);

}  // namespace canlog_tool
