#include "hil/emulator/slcan_adapter_emulator.hpp"

#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "drivers/slcan/slcan_codec.hpp"

namespace omnileap::hil {

SlcanAdapterEmulator::SlcanAdapterEmulator(const SlcanEmulatorOptions& options) : options_(options) {}

SlcanAdapterEmulator::~SlcanAdapterEmulator() {
  hangUp();
  if (slave_ >= 0) ::close(slave_);
}

bool SlcanAdapterEmulator::start() {
  termios tio;
  std::memset(&tio, 0, sizeof(tio));
  ::cfmakeraw(&tio);
  ::cfsetispeed(&tio, B115200);  // not B0, which means "hang up" on a tty
  ::cfsetospeed(&tio, B115200);
  if (::openpty(&master_, &slave_, slave_path_, &tio, nullptr) != 0) {
    std::snprintf(error_, sizeof(error_), "openpty failed: %s", std::strerror(errno));
    return false;
  }
  const int fl = ::fcntl(master_, F_GETFL);
  ::fcntl(master_, F_SETFL, fl | O_NONBLOCK);
  // The emulator keeps its slave fd open so the master never reads EIO while
  // the host has not opened (or has closed) the device.
  return true;
}

void SlcanAdapterEmulator::hangUp() {
  if (master_ >= 0) ::close(master_);
  master_ = -1;
  // Dropping our slave fd too: the pty is now a dead line for the host.
  if (slave_ >= 0) ::close(slave_);
  slave_ = -1;
}

void SlcanAdapterEmulator::answer(const char* s, size_t n) {
  if (!options_.answer_commands) return;
  injectRaw(s, n);
}

void SlcanAdapterEmulator::refuse() {
  ++counters_.refused;
  answer("\a", 1);
}

bool SlcanAdapterEmulator::injectRaw(const char* bytes, size_t n) {
  if (out_pos_ > 0 && out_len_ + n > sizeof(out_)) {  // compact
    std::memmove(out_, out_ + out_pos_, out_len_ - out_pos_);
    out_len_ -= out_pos_;
    out_pos_ = 0;
  }
  if (out_len_ + n > sizeof(out_)) return false;
  std::memcpy(out_ + out_len_, bytes, n);
  out_len_ += n;
  return true;
}

bool SlcanAdapterEmulator::canSend(const can::CanFrame& f, int timestamp_ms) {
  char line[slcan::kMaxFrameLine];
  const size_t n = slcan::formatFrame(f, line, sizeof(line), timestamps_ ? (timestamp_ms < 0 ? 0 : timestamp_ms) : -1);
  if (!open_ || n == 0 || !injectRaw(line, n)) {
    ++counters_.dropped_to_host;
    return false;
  }
  ++counters_.frames_to_host;
  return true;
}

void SlcanAdapterEmulator::handleLine(const char* line, size_t n) {
  ++counters_.commands;
  if (n == 0) {  // bare CR: Lawicel answers OK
    ok();
    return;
  }
  const char c = line[0];
  auto hexDigits = [&](size_t from, size_t count) {
    if (n != from + count) return false;
    for (size_t i = from; i < n; ++i)
      if (slcan::hexValue(line[i]) < 0) return false;
    return true;
  };
  switch (c) {
    case 'S':
      if (open_ || n != 2 || line[1] < '0' || line[1] > '8') return refuse();
      bitrate_code_ = line[1] - '0';
      return ok();
    case 's':
      if (open_ || !hexDigits(1, 4)) return refuse();
      bitrate_code_ = -2;  // custom BTR
      return ok();
    case 'O':
    case 'L':
      if (open_ || n != 1 || bitrate_code_ == -1) return refuse();
      open_ = true;
      listen_only_ = c == 'L';
      return ok();
    case 'C':
      if (!open_ || n != 1) return refuse();
      open_ = false;
      listen_only_ = false;
      return ok();
    case 'F': {
      if (!open_ || n != 1) return refuse();
      char a[4];
      std::snprintf(a, sizeof(a), "F%02X", status_flags_);
      status_flags_ = 0;
      answer(a, 3);
      return ok();
    }
    case 'V': return n == 1 ? answer("V1013\r", 6) : refuse();
    case 'v': return n == 1 ? answer("vEMU\r", 5) : refuse();
    case 'N': return n == 1 ? answer("NEMU1\r", 6) : refuse();
    case 'Z':
      if (open_ || n != 2 || (line[1] != '0' && line[1] != '1')) return refuse();
      timestamps_ = line[1] == '1';
      return ok();
    case 'M':
    case 'm':
      if (open_ || !hexDigits(1, 8)) return refuse();
      return ok();
    case 't':
    case 'T':
    case 'r':
    case 'R': {
      can::CanFrame f;
      bool has_ts = false;
      uint16_t ts = 0;
      // Hosts send frames without a stamp.
      if (!open_ || listen_only_ || slcan::parseFrameLine(line, n, f, has_ts, ts) != slcan::Malformed::kNone ||
          has_ts || !from_host_.push(f))
        return refuse();
      ++counters_.frames_from_host;
      if (options_.tx_ack_z) return answer(f.extended ? "Z\r" : "z\r", 2);
      return ok();
    }
    default: return refuse();
  }
}

bool SlcanAdapterEmulator::pump() {
  if (master_ < 0) return false;
  char buf[256];
  // Read only while the CAN side has room for every frame a read can hold
  // (a frame PDU is at least 6 bytes): like a real adapter, a slow CAN side
  // back-pressures the host through the tty instead of refusing frames.
  while (from_host_.kCapacity - from_host_.size() >= sizeof(buf) / 6 + 1) {
    const ssize_t r = ::read(master_, buf, sizeof(buf));
    if (r <= 0) break;  // EAGAIN (nothing), or EIO: no slave open
    for (ssize_t i = 0; i < r; ++i) {
      const char ch = buf[i];
      if (ch == '\r') {
        if (line_overflow_) {
          ++counters_.commands;
          refuse();
        } else {
          handleLine(line_, line_len_);
        }
        line_len_ = 0;
        line_overflow_ = false;
      } else if (line_len_ < sizeof(line_)) {
        line_[line_len_++] = ch;
      } else {
        line_overflow_ = true;
      }
    }
  }
  if (out_pos_ < out_len_) {
    const size_t want = options_.byte_at_a_time ? 1 : out_len_ - out_pos_;
    const ssize_t w = ::write(master_, out_ + out_pos_, want);
    if (w > 0) out_pos_ += static_cast<size_t>(w);
    if (out_pos_ == out_len_) out_pos_ = out_len_ = 0;
  }
  return true;
}

void SlcanAdapterEmulator::pumpAll(int max_calls) {
  for (int i = 0; i < max_calls && master_ >= 0; ++i) {
    pump();
    if (pendingOutput() == 0) {
      pump();  // one more read for input that arrived meanwhile
      if (pendingOutput() == 0) return;
    }
  }
}

}  // namespace omnileap::hil
