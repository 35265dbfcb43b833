#include "platform/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace omnileap::platform {

namespace {

// The temporary files still open, removed by an atexit handler when the
// process ends through exit() (a usage error, Cli::fail) with an output
// uncommitted: destructors of locals do not run then. Opens and commits
// happen on the main thread.
constexpr int kMaxOpen = 16;
OutputFile* g_open[kMaxOpen] = {};
bool g_atexit = false;

void removeUncommitted() {
  for (OutputFile*& o : g_open)
    if (o) {
      o->discard();
      o = nullptr;
    }
}

void track(OutputFile* o) {
  if (!g_atexit) g_atexit = std::atexit(&removeUncommitted) == 0;
  for (OutputFile*& slot : g_open)
    if (!slot) {
      slot = o;
      return;
    }
}

void untrack(OutputFile* o) {
  for (OutputFile*& slot : g_open)
    if (slot == o) slot = nullptr;
}

// Standard output's first OS error (captureStdoutErrors).
int g_stdout_err = 0;

ssize_t stdoutWrite(void*, const char* buf, size_t n) {
  size_t done = 0;
  while (done < n) {
    const ssize_t k = ::write(1, buf + done, n - done);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) {
      if (g_stdout_err == 0) g_stdout_err = k < 0 ? errno : EIO;
      errno = g_stdout_err;
      return -1;
    }
    done += size_t(k);
  }
  return ssize_t(n);
}

const char* g_prog = nullptr;
bool g_stdout_reported = false;

// The last atexit handler to run (registered first, in main): every exit
// path (a --help that returns 0, exit() after a message) has its standard
// output checked; a failure is reported and the status made 1.
void checkStdoutAtExit() {
  if (g_stdout_reported) return;
  char msg[160];
  if (checkStdout(msg, sizeof msg)) return;
  std::fprintf(stderr, "%s: %s\n", g_prog ? g_prog : "?", msg);
  ::_exit(1);
}

}  // namespace

void captureStdoutErrors(const char* prog) {
  g_prog = prog;
  std::atexit(&checkStdoutAtExit);
  cookie_io_functions_t io{};
  io.write = &stdoutWrite;
  std::FILE* f = ::fopencookie(nullptr, "w", io);
  if (!f) return;  // keep the plain stdout: errors are still seen, as EIO
  std::setvbuf(f, nullptr, ::isatty(1) ? _IOLBF : _IOFBF, BUFSIZ);
  std::fflush(stdout);
  stdout = f;  // glibc: stdin, stdout and stderr are ordinary variables
}

long OutputFile::cookieWrite(void* self, const char* buf, size_t n) {
  auto* o = static_cast<OutputFile*>(self);
  size_t done = 0;
  while (done < n) {
    const ssize_t k = ::write(o->fd_, buf + done, n - done);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) {
      if (o->err_ == 0) o->err_ = k < 0 ? errno : EIO;
      errno = o->err_;
      return -1;  // stdio marks the stream in error
    }
    done += size_t(k);
  }
  return long(n);
}

int OutputFile::cookieClose(void* self) {
  auto* o = static_cast<OutputFile*>(self);
  const int fd = o->fd_;
  o->fd_ = -1;
  if (::close(fd) != 0) {
    if (o->err_ == 0) o->err_ = errno;
    return -1;
  }
  return 0;
}

void OutputFile::fail(const char* what, int err) {
  if (msg_[0]) return;  // keep the first cause
  std::snprintf(msg_, sizeof msg_, "%s %s: %s", what, path_, std::strerror(err ? err : EIO));
}

bool OutputFile::open(const char* path) {
  discard();
  msg_[0] = '\0';
  err_ = 0;
  done_ = false;
  in_place_ = is_stdout_ = false;
  if (std::strlen(path) >= kPathCap) {
    std::snprintf(path_, sizeof path_, "%.64s...", path);
    fail("cannot write", ENAMETOOLONG);
    return false;
  }
  std::snprintf(path_, sizeof path_, "%s", path);
  if (path_[0] == '\0') {
    fail("cannot write", ENOENT);
    return false;
  }
  if (std::strcmp(path_, "-") == 0) {
    std::snprintf(path_, sizeof path_, "standard output");
    f_ = stdout;
    in_place_ = is_stdout_ = true;
    return true;
  }
  struct stat st;
  const bool exists = ::stat(path_, &st) == 0;
  if (exists && S_ISDIR(st.st_mode)) {
    fail("cannot write", EISDIR);
    return false;
  }
  in_place_ = exists && !S_ISREG(st.st_mode);
  if (in_place_) {
    fd_ = ::open(path_, O_WRONLY | O_CLOEXEC);
  } else {
    std::snprintf(tmp_, sizeof tmp_, "%s.part-%ld", path_, long(::getpid()));
    fd_ = ::open(tmp_, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  }
  if (fd_ < 0) {
    fail("cannot write", errno);
    tmp_[0] = '\0';
    return false;
  }
  if (!in_place_) track(this);
  cookie_io_functions_t io{};
  io.write = [](void* c, const char* b, size_t n) -> ssize_t { return ssize_t(cookieWrite(c, b, n)); };
  io.close = &cookieClose;
  f_ = ::fopencookie(this, "w", io);
  if (!f_) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    if (!in_place_) ::unlink(tmp_);
    tmp_[0] = '\0';
    fail("cannot write", e);
    return false;
  }
  return true;
}

bool OutputFile::ok() const { return f_ && err_ == 0 && !std::ferror(f_); }

bool OutputFile::commit() {
  if (done_) return msg_[0] == '\0';
  if (!f_) {
    if (!msg_[0]) fail("cannot write", EBADF);
    return false;
  }
  done_ = true;
  untrack(this);
  if (is_stdout_) {
    errno = 0;
    const bool flushed = std::fflush(stdout) == 0;
    const int e = g_stdout_err ? g_stdout_err : errno;
    f_ = nullptr;
    if (!flushed || std::ferror(stdout)) {
      fail("cannot write", e);
      return false;
    }
    return true;
  }
  errno = 0;
  const bool flushed = std::fflush(f_) == 0 && !std::ferror(f_);
  int e = err_ ? err_ : errno;
  const bool closed = std::fclose(f_) == 0;  // closes fd_ through cookieClose
  f_ = nullptr;
  if (!closed && !e) e = err_ ? err_ : errno;
  if (!flushed || !closed || err_) {
    fail("cannot write", err_ ? err_ : e);
    if (!in_place_) ::unlink(tmp_);
    tmp_[0] = '\0';
    return false;
  }
  if (!in_place_ && ::rename(tmp_, path_) != 0) {
    fail("cannot rename the finished file into", errno);
    ::unlink(tmp_);
    tmp_[0] = '\0';
    return false;
  }
  tmp_[0] = '\0';
  return true;
}

void OutputFile::discard() {
  untrack(this);
  if (f_ && !is_stdout_) std::fclose(f_);
  f_ = nullptr;
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (tmp_[0] && !in_place_) ::unlink(tmp_);
  tmp_[0] = '\0';
}

bool checkStdout(char* msg, size_t cap) {
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  const int e = g_stdout_err ? g_stdout_err : errno;
  if (flushed && !std::ferror(stdout)) return true;
  std::snprintf(msg, cap, "cannot write standard output: %s", std::strerror(e ? e : EIO));
  return false;
}

int finishStdout(const char* prog, int rc, int failed_status) {
  char msg[160];
  g_stdout_reported = true;  // this is the report: none again at exit
  if (checkStdout(msg, sizeof msg)) return rc;
  std::fprintf(stderr, "%s: %s\n", prog, msg);
  return rc != 0 ? rc : failed_status;
}

}  // namespace omnileap::platform
