// Checked output: every write, the flush and the close of a result file or
// of standard output is checked, and a failure is reported with the path and
// the OS error ("cannot write x.json: No space left on device").
//
// OutputFile never leaves a result looking complete: a regular file is
// written under a temporary name in the same directory ("<path>.part-<pid>",
// so the final rename is atomic) and renamed to its name by commit() only
// when every byte was written, flushed and closed; otherwise (a failed
// write, discard(), or the object destroyed uncommitted) the temporary file
// is removed and an existing file of that name is left as it was (also when
// the process ends through exit() with the output uncommitted: an atexit
// handler removes it). A path
// that exists and is not a regular file (a device such as /dev/full, a pipe)
// is written in place; "-" is standard output. open() creates the temporary
// file, so an unwritable path (missing directory, no permission) is refused
// before any work starts.
//
// The stream is a stdio FILE* (fprintf as usual); its writes go through a
// cookie that keeps the first OS error, so the message names the real cause
// even when a later call succeeds. No heap in this code (glibc's stdio
// buffers are its own); no exceptions.
#pragma once

#include <cstddef>
#include <cstdio>

namespace omnileap::platform {

class OutputFile {
 public:
  OutputFile() = default;
  ~OutputFile() { discard(); }
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // Creates the temporary file (or opens the device / standard output).
  // false: message() says why; nothing was created.
  bool open(const char* path);
  bool isOpen() const { return f_ != nullptr; }
  std::FILE* stream() const { return f_; }
  // No write has failed so far (a failed write may show only at commit:
  // stdio buffers).
  bool ok() const;
  // Flush, close and rename into place. false: message() says why, the
  // temporary file is gone. Idempotent once done.
  bool commit();
  // Closes and removes the temporary file (nothing is renamed).
  void discard();

  const char* path() const { return path_; }
  // "cannot write PATH: <strerror>" after a failure, "" before.
  const char* message() const { return msg_; }

 private:
  static long cookieWrite(void* self, const char* buf, size_t n);
  static int cookieClose(void* self);
  void fail(const char* what, int err);

  static constexpr size_t kPathCap = 4096;
  char path_[kPathCap] = {};
  char tmp_[kPathCap + 32] = {};
  char msg_[kPathCap + 160] = {};
  std::FILE* f_ = nullptr;
  int fd_ = -1;
  int err_ = 0;           // first OS error of a write
  bool in_place_ = false;  // device, pipe or standard output: no rename
  bool is_stdout_ = false;
  bool done_ = false;
};

// Call first in main: standard output becomes a stream over fd 1 that
// keeps its first OS error, so checkStdout names the cause ("No space left
// on device") even when the failed write was an earlier, implicit flush.
// Also registers a check at exit for the paths that never reach
// finishStdout (--help, exit() after a usage message): a failed standard
// output is reported as "<prog>: cannot write standard output: ..." and
// the exit status becomes 1.
void captureStdoutErrors(const char* prog);

// fflush(stdout) and its error state: false (and "cannot write standard
// output: <strerror>" in msg) when any write to stdout failed.
bool checkStdout(char* msg, size_t cap);

// The end of a tool's main: when standard output could not be written,
// prints "<prog>: cannot write standard output: ..." on stderr and returns
// `failed_status` (a non-zero exit status); otherwise returns rc.
int finishStdout(const char* prog, int rc, int failed_status = 1);

}  // namespace omnileap::platform
