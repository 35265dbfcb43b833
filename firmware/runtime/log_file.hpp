// One output file of the logger thread: a fixed buffer of whole lines in
// front of a non-blocking file descriptor, with every write and the close
// checked. A reader that stops reading (a FIFO, a pipe to a stalled
// program) never blocks the logger for longer than the caller's deadline:
// writes wait for POLLOUT in short slices and give up when asked; what was
// not written is counted in lines, never silently dropped. The first OS
// error is kept with the path ("<path>: No space left on device"). No heap.
#pragma once

#include <cstddef>
#include <cstdint>

namespace omnileap::fwrt {

class LogFile {
 public:
  static constexpr size_t kBufferBytes = 64 * 1024;

  LogFile() = default;
  ~LogFile();
  LogFile(const LogFile&) = delete;
  LogFile& operator=(const LogFile&) = delete;

  // Creates / truncates `path` (kept by pointer: argv or static storage).
  // A FIFO without a reader is refused (the run would otherwise have no log).
  bool open(const char* path);
  bool isOpen() const { return fd_ >= 0; }
  const char* path() const { return path_ ? path_ : ""; }

  // Writes `line` (with its '\n') now, waiting at most timeout_ms: the header
  // written before the run, so an unwritable file is refused before it starts.
  bool writeNow(const char* line, size_t n, int timeout_ms);

  // Appends one whole line (ending in '\n') to the buffer, flushing first
  // when it does not fit. `comment`: a '#' line (not counted as data).
  // Waits for the reader while !give_up(ctx); false (the line counted as
  // unwritten) after a write error or when told to give up.
  using GiveUpFn = bool (*)(void* ctx);
  bool append(const char* line, size_t n, bool comment, GiveUpFn give_up, void* ctx);
  // Writes the buffer out, waiting while !give_up(ctx). True when empty.
  bool flush(GiveUpFn give_up, void* ctx);
  // Counts the data lines still buffered as unwritten and discards them.
  void abandon();
  // Closes the fd (close() checked). False on any error since open().
  bool close();

  // Data lines written, the header of writeNow() not included.
  uint64_t linesWritten() const { return lines_written_ - header_lines_; }
  uint64_t linesUnwritten() const { return lines_unwritten_; }
  bool failed() const { return err_ != 0; }
  int error() const { return err_; }
  // "<path>: <strerror>" of the first failure ("" when none).
  const char* errorText() const { return err_text_; }

 private:
  enum class Write { kDone, kWouldBlock, kError };
  Write writeSome();
  void fail(int e, const char* what);
  // Data lines (not comments) that end in buf_[from, len_).
  uint64_t dataLinesFrom(size_t from) const;
  bool lineAtIsComment(size_t pos) const;
  void compact();

  const char* path_ = nullptr;
  int fd_ = -1;
  char buf_[kBufferBytes];
  size_t pos_ = 0, len_ = 0;  // buf_[pos_, len_) is not written yet
  // After compact(), buf_[0] may be in the middle of a line: whether that
  // line is a comment.
  bool zero_is_line_start_ = true;
  bool zero_line_comment_ = false;
  uint64_t lines_written_ = 0;  // data lines completely written
  uint64_t lines_unwritten_ = 0;
  uint64_t header_lines_ = 0;  // writeNow() lines counted in lines_written_
  int err_ = 0;
  char err_text_[320] = {0};
};

}  // namespace omnileap::fwrt
