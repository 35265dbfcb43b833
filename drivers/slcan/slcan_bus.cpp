#include "drivers/slcan/slcan_bus.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>

namespace omnileap::can {

namespace {

speed_t speedOf(unsigned baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 2000000: return B2000000;
    case 3000000: return B3000000;
    default: return B0;
  }
}

bool vanishedErrno(int e) { return e == EIO || e == ENXIO || e == ENODEV || e == EBADF; }

}  // namespace

SlcanBus::SlcanBus(const char* device_path, const FilterList& filters, const SlcanOptions& options)
    : filters_(filters), options_(options) {
  std::snprintf(path_, sizeof(path_), "%s", device_path ? device_path : "");
}

SlcanBus::~SlcanBus() { close(); }

void SlcanBus::close() {
  if (fd_ >= 0) {
    const char c[] = "C\r";
    if (::write(fd_, c, 2) < 0) { /* best effort: the device may be gone */ }
    ::close(fd_);
  }
  fd_ = -1;
  state_ = BusState::kStopped;
  tx_len_ = 0;
  rx_.clear();
  parser_.reset();
}

void SlcanBus::vanish(const char* what, int e) {
  ++counters_.io_errors;
  if (e)
    setError("%s: device vanished (%s: %s, %s)", path_, what, errnoName(e), std::strerror(e));
  else
    setError("%s: device vanished (%s)", path_, what);
  // Frames still in the tx buffer are lost: one '\r' per PDU.
  for (size_t i = 0; i < tx_len_; ++i) counters_.tx_dropped += tx_[i] == '\r';
  tx_len_ = 0;
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  state_ = BusState::kStopped;
}

bool SlcanBus::writeAllBlocking(const char* s, size_t n) {
  size_t off = 0;
  int stalls = 0;
  while (off < n) {
    const ssize_t w = ::write(fd_, s + off, n - off);
    if (w > 0) {
      off += static_cast<size_t>(w);
      continue;
    }
    if (w < 0 && errno == EINTR) continue;
    if (w < 0 && errno != EAGAIN) {
      vanish("write", errno);
      return false;
    }
    // Output full: wait for room, at most the answer timeout, a few times.
    if (++stalls > 3) {
      setError("%s: write stalled (tty output full for %d ms)", path_, 3 * options_.answer_timeout_ms);
      return false;
    }
    timespec ts{options_.answer_timeout_ms / 1000, (options_.answer_timeout_ms % 1000) * 1000000L};
    pollfd p{fd_, POLLOUT, 0};
    ::ppoll(&p, 1, &ts, nullptr);
  }
  return true;
}

SlcanBus::Answer SlcanBus::command(const char* cmd) {
  if (!writeAllBlocking(cmd, std::strlen(cmd))) return fd_ < 0 ? Answer::kDown : Answer::kNone;
  last_answer_ = slcan::EventKind::kNone;
  const int64_t t = int64_t(options_.answer_timeout_ms) * 1000000LL;
  WaitTime left = waitTime(0, t);
  for (;;) {
    rx_.clear();  // frames before our "O" are not the caller's; keep room to read the answer
    if (!readInput()) return Answer::kDown;
    if (last_answer_ == slcan::EventKind::kOk || last_answer_ == slcan::EventKind::kText) return Answer::kOk;
    if (last_answer_ == slcan::EventKind::kError) return Answer::kError;
    if (left.sec == 0 && left.nsec == 0) break;
    const int rev = waitReadable(fd_, left);
    if (rev < 0) {
      vanish("ppoll", -rev);
      return Answer::kDown;
    }
    if (rev == 0) break;
  }
  ++slcan_.unanswered;
  return Answer::kNone;
}

Status SlcanBus::open() {
  close();
  clearError();
  if (path_[0] == '\0') {
    setError("SLCAN: empty device path");
    return Status::kInvalid;
  }
  const speed_t speed = speedOf(options_.uart_baud);
  if (speed == B0) {
    setError("%s: unsupported UART baud %u", path_, options_.uart_baud);
    return Status::kInvalid;
  }
  char cmd[8] = {0};  // formatBitrate writes no NUL
  if (slcan::formatBitrate(options_.bitrate_code, cmd, sizeof(cmd)) == 0) {
    setError("%s: bad SLCAN bit-rate code S%d (0..8)", path_, options_.bitrate_code);
    return Status::kInvalid;
  }
  const int fd = ::open(path_, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    setError("%s: cannot open SLCAN device: %s (%s)%s", path_, errnoName(e), std::strerror(e),
             e == ENOENT ? ": is the adapter plugged in? (ls /dev/ttyACM* /dev/ttyUSB*)"
             : e == EACCES ? ": add the user to the dialout group"
                            : "");
    return e == ENOENT || e == ENODEV || e == ENXIO ? Status::kNoDevice : Status::kIo;
  }
  termios tio;
  if (::tcgetattr(fd, &tio) != 0) {
    const int e = errno;
    setError("%s: not a serial device (tcgetattr: %s, %s)", path_, errnoName(e), std::strerror(e));
    ::close(fd);
    return Status::kInvalid;
  }
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS);
  // VMIN 1 with O_NONBLOCK: "no data" is EAGAIN, so read() == 0 can only
  // mean hang-up / end of file (with VMIN 0 a tty returns 0 when idle).
  tio.c_cc[VMIN] = 1;
  tio.c_cc[VTIME] = 0;
  ::cfsetispeed(&tio, speed);
  ::cfsetospeed(&tio, speed);
  if (::tcsetattr(fd, TCSANOW, &tio) != 0) {
    const int e = errno;
    setError("%s: tcsetattr (raw mode) failed: %s (%s)", path_, errnoName(e), std::strerror(e));
    ::close(fd);
    return Status::kIo;
  }
  ::tcflush(fd, TCIOFLUSH);
  fd_ = fd;
  parser_.reset();

  // Clear a half-typed command in the adapter and swallow its answers (up
  // to three), then close the channel (either answer is fine).
  if (!writeAllBlocking("\r\r\r", 3)) {
    if (fd_ >= 0) close();
    return Status::kNetDown;
  }
  {
    WaitTime left = waitTime(0, int64_t(options_.answer_timeout_ms) * 1000000LL);
    // Frames from an adapter left open by an earlier process are discarded
    // (rx_.clear()), so the rx queue never stops the draining.
    while (readInput() && (left.sec > 0 || left.nsec > 0) && waitReadable(fd_, left) > 0) rx_.clear();
    if (fd_ < 0) return Status::kNetDown;
  }
  if (command("C\r") == Answer::kDown) return Status::kNetDown;
  Answer a = command(cmd);
  if (a == Answer::kDown) return Status::kNetDown;
  if (a == Answer::kError) {
    setError("%s: adapter refused bit rate S%d (answered BEL)", path_, options_.bitrate_code);
    close();
    return Status::kIo;
  }
  if (options_.timestamps) {
    a = command("Z1\r");
    if (a == Answer::kDown) return Status::kNetDown;
    if (a == Answer::kError) {
      setError("%s: adapter refused timestamps Z1 (answered BEL)", path_);
      close();
      return Status::kIo;
    }
  }
  a = command(options_.listen_only ? "L\r" : "O\r");
  if (a == Answer::kDown) return Status::kNetDown;
  if (a == Answer::kError) {
    setError("%s: adapter refused to open the channel (%s answered BEL)", path_, options_.listen_only ? "L" : "O");
    close();
    return Status::kIo;
  }
  rx_.clear();  // nothing from before the channel was opened
  have_stamp_ = false;
  stamp_wraps_ = 0;
  state_ = BusState::kActive;
  return Status::kOk;
}

bool SlcanBus::queueBytes(const char* s, size_t n) {
  if (tx_len_ + n > sizeof(tx_)) return false;
  std::memcpy(tx_ + tx_len_, s, n);
  tx_len_ += n;
  return true;
}

void SlcanBus::flushTx() {
  while (tx_len_ > 0 && fd_ >= 0) {
    const ssize_t w = ::write(fd_, tx_, tx_len_);
    if (w > 0) {
      const size_t k = static_cast<size_t>(w);
      std::memmove(tx_, tx_ + k, tx_len_ - k);
      tx_len_ -= k;
      continue;
    }
    if (w < 0 && errno == EINTR) continue;
    if (w < 0 && errno != EAGAIN) vanish("write", errno);
    return;  // EAGAIN: the rest goes on the next tick
  }
}

Status SlcanBus::send(const CanFrame& frame) {
  if (fd_ < 0) {
    ++counters_.tx_dropped;
    return Status::kNetDown;
  }
  char line[slcan::kMaxFrameLine];
  const size_t n = slcan::formatFrame(frame, line, sizeof(line));
  if (n == 0) {
    ++counters_.tx_dropped;
    return Status::kInvalid;
  }
  if (!queueBytes(line, n)) {
    flushTx();  // make room if the tty has some now
    if (fd_ < 0 || !queueBytes(line, n)) {
      ++counters_.tx_queue_full;
      ++counters_.tx_dropped;
      return fd_ < 0 ? Status::kNetDown : Status::kTxFull;
    }
  }
  ++counters_.frames_out;
  flushTx();
  if (fd_ < 0) return Status::kNetDown;
  return tx_len_ == 0 ? Status::kOk : Status::kQueued;
}

Status SlcanBus::requestStatus() {
  if (fd_ < 0) return Status::kNetDown;
  if (!queueBytes("F\r", 2)) return Status::kTxFull;
  flushTx();
  return fd_ < 0 ? Status::kNetDown : Status::kOk;
}

void SlcanBus::handle(const slcan::Event& ev) {
  using slcan::EventKind;
  switch (ev.kind) {
    case EventKind::kNone: return;
    case EventKind::kFrame: {
      if (!filters_.matches(ev.frame)) return;
      CanFrame f = ev.frame;
      if (ev.has_timestamp) {
        if (have_stamp_ && ev.timestamp_ms < last_stamp_) ++stamp_wraps_;
        have_stamp_ = true;
        last_stamp_ = ev.timestamp_ms;
        f.timestamp_ns = (stamp_wraps_ * int64_t(slcan::kTimestampWrapMs) + ev.timestamp_ms) * 1000000LL;
      }
      if (!rx_.push(f)) ++counters_.dropped;
      return;
    }
    case EventKind::kOk: ++slcan_.ok_answers; break;
    case EventKind::kError:
      ++slcan_.error_answers;
      if (state_ != BusState::kStopped) ++counters_.error_frames;
      break;
    case EventKind::kTxAck: ++slcan_.tx_acks; break;
    case EventKind::kStatus: {
      ++slcan_.status_replies;
      slcan_.last_status = ev.status;
      if (ev.status & (slcan::status::kDataOverrun | slcan::status::kRxFifoFull)) ++counters_.dropped;
      if (ev.status & (slcan::status::kErrorWarning | slcan::status::kErrorPassive | slcan::status::kBusError))
        ++counters_.error_frames;
      if (state_ != BusState::kStopped) {
        if (ev.status & slcan::status::kErrorPassive) setState(BusState::kPassive);
        else if (ev.status & slcan::status::kErrorWarning) setState(BusState::kWarning);
        else setState(BusState::kActive);
      }
      break;
    }
    case EventKind::kText:
      std::memcpy(text_, ev.text, size_t(ev.text_len) + 1);
      break;
    case EventKind::kMalformed: ++counters_.malformed; return;
  }
  last_answer_ = ev.kind;
}

bool SlcanBus::readInput() {
  uint8_t buf[512];
  for (;;) {
    if (fd_ < 0) return false;
    // The shortest PDU that yields a frame is 6 bytes ("t0000\r"): reading
    // 6 bytes per free rx slot can never overflow the rx queue.
    const size_t room = (kSlcanRxQueue - rx_.size()) * 6;
    if (room == 0) return true;
    const size_t want = room < sizeof(buf) ? room : sizeof(buf);
    const ssize_t r = ::read(fd_, buf, want);
    if (r == 0) {
      vanish("read returned 0, end of file / hang-up", 0);
      return false;
    }
    if (r < 0) {
      const int e = errno;
      if (e == EAGAIN || e == EINTR) return true;
      if (vanishedErrno(e)) {
        vanish("read", e);
        return false;
      }
      ++counters_.io_errors;
      setError("%s: read failed: %s (%s)", path_, errnoName(e), std::strerror(e));
      return true;
    }
    const uint8_t* p = buf;
    size_t n = static_cast<size_t>(r);
    slcan::Event ev;
    while (n > 0 || parser_.hasPending()) {
      const size_t used = parser_.feed(p, n, ev);
      p += used;
      n -= used;
      handle(ev);
      if (used == 0 && ev.kind == slcan::EventKind::kNone) break;
    }
    if (static_cast<size_t>(r) < want) return true;  // drained
  }
}

bool SlcanBus::receive(CanFrame& frame) {
  if (rx_.empty() && fd_ >= 0) readInput();
  if (!rx_.pop(frame)) return false;
  ++counters_.frames_in;
  return true;
}

PollResult SlcanBus::poll(int64_t now_ns, int64_t deadline_ns) {
  if (fd_ < 0) return rx_.empty() ? PollResult::kDown : PollResult::kReady;
  if (tx_len_ > 0) flushTx();
  if (!rx_.empty()) return PollResult::kReady;
  if (!readInput()) return rx_.empty() ? PollResult::kDown : PollResult::kReady;
  if (!rx_.empty()) return PollResult::kReady;
  WaitTime left = waitTime(now_ns, deadline_ns);
  while (left.sec > 0 || left.nsec > 0) {
    const int rev = waitReadable(fd_, left);
    if (rev < 0) {
      vanish("ppoll", -rev);
      return PollResult::kDown;
    }
    if (rev == 0) break;
    if (!readInput()) return rx_.empty() ? PollResult::kDown : PollResult::kReady;
    if (!rx_.empty()) return PollResult::kReady;
    if (rev & (POLLHUP | POLLERR | POLLNVAL)) {
      vanish(rev & POLLNVAL ? "ppoll: POLLNVAL" : "ppoll: hang-up", 0);
      return PollResult::kDown;
    }
    // Only a partial PDU or an answer arrived: wait for the rest of the time.
  }
  return PollResult::kTimeout;
}

}  // namespace omnileap::can
