// Streaming reader of candump log files in constant memory: one fixed
// read chunk and one fixed line buffer, whatever the file size. Bytes come
// from a caller-supplied read function (a file, a pipe, a memory buffer), so
// this stays free of I/O and heap. Every line is accounted for: records,
// comments, malformed lines (with line number, column and reason) and
// over-long lines; nothing is dropped silently.
#pragma once

#include <cstddef>
#include <cstdint>

#include "drivers/canlog/candump_line.hpp"

namespace omnileap::canlog {

// Reads up to n bytes into buf; returns the count, 0 at end of input, < 0 on error.
using ReadFn = long (*)(void* ctx, char* buf, size_t n);

class CandumpReader {
 public:
  static constexpr size_t kLineCapacity = 512;   // longer lines are reported as kLineTooLong
  static constexpr size_t kChunk = 4096;

  CandumpReader(ReadFn read, void* ctx) : read_(read), ctx_(ctx) {}

  enum class Event : uint8_t {
    kRecord,    // `record()` holds the parsed line
    kComment,   // line() is a comment (not starting with '(')
    kError,     // malformed: error(), errorColumn(), line()
    kEnd,       // end of input
    kReadError  // the read function failed
  };
  Event next();

  const LogRecord& record() const { return rec_; }
  // The current line (NUL-terminated, without '\n'; truncated for kLineTooLong).
  const char* line() const { return line_; }
  size_t lineLength() const { return line_len_; }
  uint64_t lineNumber() const { return line_no_; }
  ParseError error() const { return err_; }
  size_t errorColumn() const { return err_col_; }

  uint64_t records() const { return records_; }
  uint64_t comments() const { return comments_; }
  uint64_t errors() const { return errors_; }

 private:
  bool fill();  // refills chunk_; false at end or error

  ReadFn read_;
  void* ctx_;
  char chunk_[kChunk];
  size_t pos_ = 0, end_ = 0;
  bool eof_ = false, read_failed_ = false;
  char line_[kLineCapacity + 1] = {0};
  size_t line_len_ = 0;
  uint64_t line_no_ = 0;
  LogRecord rec_;
  ParseError err_ = ParseError::kOk;
  size_t err_col_ = 0;
  uint64_t records_ = 0, comments_ = 0, errors_ = 0;
};

}  // namespace omnileap::canlog
