#include "firmware/runtime/log_file.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <climits>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace omnileap::fwrt {

namespace {
constexpr int kPollSliceMs = 20;  // how often a waiting write looks at give_up()
constexpr size_t kAtomicBytes = PIPE_BUF;  // 4096 on Linux
}  // namespace

LogFile::~LogFile() {
  if (fd_ >= 0) ::close(fd_);
}

void LogFile::fail(int e, const char* what) {
  if (err_ != 0) return;
  err_ = e;
  std::snprintf(err_text_, sizeof err_text_, "%s: %s%s", path(), what, std::strerror(e));
}

bool LogFile::open(const char* path) {
  path_ = path;
  // O_NONBLOCK: a FIFO without a reader fails with ENXIO instead of blocking
  // the start, and writes to a pipe or FIFO that is full return EAGAIN
  // instead of blocking the logger thread (on a regular file it is ignored).
  fd_ = ::open(path, O_WRONLY | O_CREAT | O_TRUNC | O_NONBLOCK | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    const int e = errno;
    if (e == ENXIO) {
      err_ = e;
      std::snprintf(err_text_, sizeof err_text_, "%s: a FIFO with no reader (start the reader first)", path);
    } else {
      fail(e, "");
    }
    return false;
  }
  return true;
}

uint64_t LogFile::dataLinesFrom(size_t from) const {
  uint64_t n = 0;
  bool comment = lineAtIsComment(from);
  for (size_t i = from; i < len_; ++i) {
    if (buf_[i] != '\n') continue;
    if (!comment) ++n;
    comment = i + 1 < len_ && buf_[i + 1] == '#';
  }
  return n;
}

bool LogFile::lineAtIsComment(size_t pos) const {
  size_t i = pos;
  while (i > 0 && buf_[i - 1] != '\n') --i;
  if (i == 0 && !zero_is_line_start_) return zero_line_comment_;
  return i < len_ && buf_[i] == '#';
}

void LogFile::compact() {
  if (pos_ == 0) return;
  if (pos_ >= len_) {
    pos_ = len_ = 0;
    zero_is_line_start_ = true;
    return;
  }
  const bool comment = lineAtIsComment(pos_);
  zero_is_line_start_ = buf_[pos_ - 1] == '\n';
  zero_line_comment_ = comment;
  std::memmove(buf_, buf_ + pos_, len_ - pos_);
  len_ -= pos_;
  pos_ = 0;
}

LogFile::Write LogFile::writeSome() {
  while (pos_ < len_) {
    // At most PIPE_BUF bytes of whole lines per write(): on a pipe or FIFO
    // such a write is atomic (all or EAGAIN), so a reader that stops never
    // leaves a line cut in the middle behind.
    size_t chunk = len_ - pos_;
    if (chunk > kAtomicBytes) {
      chunk = kAtomicBytes;
      while (chunk > 0 && buf_[pos_ + chunk - 1] != '\n') --chunk;
      if (chunk == 0) chunk = kAtomicBytes;  // no line end within: cannot happen (lines < 4 KiB)
    }
    const ssize_t w = ::write(fd_, buf_ + pos_, chunk);
    if (w < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) return Write::kWouldBlock;
      fail(errno, "");
      return Write::kError;
    }
    if (w == 0) return Write::kWouldBlock;
    // Data lines whose '\n' went out with these bytes.
    const size_t end = pos_ + size_t(w);
    bool comment = lineAtIsComment(pos_);
    for (size_t i = pos_; i < end; ++i) {
      if (buf_[i] != '\n') continue;
      if (!comment) ++lines_written_;
      comment = i + 1 < len_ && buf_[i + 1] == '#';
    }
    pos_ = end;
  }
  pos_ = len_ = 0;
  zero_is_line_start_ = true;
  return Write::kDone;
}

bool LogFile::flush(GiveUpFn give_up, void* ctx) {
  if (fd_ < 0 || err_ != 0) return pos_ >= len_;
  for (;;) {
    const Write r = writeSome();
    if (r == Write::kDone) return true;
    if (r == Write::kError) return false;
    if (give_up && give_up(ctx)) return false;
    pollfd p{fd_, POLLOUT, 0};
    const int n = ::poll(&p, 1, kPollSliceMs);
    if (n > 0 && (p.revents & (POLLERR | POLLHUP)) && !(p.revents & POLLOUT)) {
      // The reader went away: the next write reports EPIPE.
      if (writeSome() == Write::kError) return false;
    }
  }
}

bool LogFile::writeNow(const char* line, size_t n, int timeout_ms) {
  struct Deadline {
    int left;
    static bool over(void* c) { return (static_cast<Deadline*>(c)->left -= kPollSliceMs) < 0; }
  } d{timeout_ms};
  const bool comment = line[0] == '#';
  if (!append(line, n, comment, &Deadline::over, &d)) return false;
  if (flush(&Deadline::over, &d)) {
    if (!comment) ++header_lines_;
    return true;
  }
  if (err_ == 0) {
    err_ = EAGAIN;
    std::snprintf(err_text_, sizeof err_text_, "%s: nothing could be written in %d ms (a reader that does not read?)",
                  path(), timeout_ms);
  }
  return false;
}

bool LogFile::append(const char* line, size_t n, bool comment, GiveUpFn give_up, void* ctx) {
  if (fd_ < 0 || err_ != 0 || n > kBufferBytes) {
    if (!comment) ++lines_unwritten_;
    return false;
  }
  if (len_ + n > kBufferBytes) {
    compact();
    if (len_ + n > kBufferBytes) {
      flush(give_up, ctx);
      compact();
    }
    if (len_ + n > kBufferBytes) {
      if (!comment) ++lines_unwritten_;
      return false;
    }
  }
  std::memcpy(buf_ + len_, line, n);
  len_ += n;
  return true;
}

void LogFile::abandon() {
  if (pos_ < len_) lines_unwritten_ += dataLinesFrom(pos_);
  pos_ = len_ = 0;
  zero_is_line_start_ = true;
}

bool LogFile::close() {
  if (fd_ < 0) return err_ == 0;
  abandon();
  if (::close(fd_) != 0 && errno != EINTR) fail(errno, "close: ");
  fd_ = -1;
  return err_ == 0;
}

}  // namespace omnileap::fwrt
