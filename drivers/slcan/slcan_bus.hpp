// SLCAN bus: a Lawicel-ASCII USB-CAN adapter (CANable, CANtact, USBtin,
// Lawicel CANUSB, ...) spoken to directly over its serial device
// (/dev/ttyACM0); no slcand, no kernel slcan driver.
//
//  - open() (at start, before the loop): open the tty non-blocking, termios
//    raw mode, flush, "\r\r\r" to clear a half-typed command, "C\r", "Sn\r"
//    (S8 = 1 Mbit/s), optionally "Z1\r" (timestamps), then "O\r" (or "L\r"
//    listen-only). Each command waits up to answer_timeout_ms for "\r" or
//    "\a"; no answer counts as accepted (CANable firmware never answers),
//    "\a" to S/O fails the open with a message naming the command.
//  - send() formats the frame into a fixed tx byte buffer and writes what
//    the tty takes; the rest goes out on the next send()/poll(). A full
//    buffer drops the frame (kTxFull, tx_queue_full and tx_dropped).
//  - poll()/receive() read and parse the input (partial PDUs are kept,
//    garbage counts malformed), apply the FilterList in software, and queue
//    frames. Adapter ms stamps (Z1) are unwrapped across the 60 s wrap into
//    timestamp_ns (adapter time since its counter started, not host time).
//  - "\a" while open counts error_frames (the adapter refused a frame or
//    command); "Fxx" (requestStatus()) updates state(): error-passive /
//    warning flags, overrun -> dropped.
//  - A vanished device (read returns 0, EIO, ENXIO, ENODEV; write EIO) closes
//    the fd: state() kStopped, poll() kDown, send() kNetDown, io_errors
//    counted, lastError() "<path>: device vanished (...)". Never a crash.
#pragma once

#include <cstddef>
#include <cstdint>

#include "drivers/can/can_bus.hpp"
#include "drivers/can/can_filter.hpp"
#include "drivers/can/spsc_queue.hpp"
#include "drivers/slcan/slcan_codec.hpp"
#include "omnileap_config.hpp"

namespace omnileap::can {

struct SlcanOptions {
  int bitrate_code = config::kCanBus.slcan_bitrate_code;  // S0..S8
  bool timestamps = config::kCanBus.slcan_timestamps;     // send Z1 (else Z0 is not sent at all)
  bool listen_only = false;                                // "L" instead of "O"
  int answer_timeout_ms = config::kCanBus.slcan_answer_timeout_ms;
  unsigned uart_baud = config::kCanBus.slcan_uart_baud;
};

inline constexpr size_t kSlcanRxQueue = 64;
inline constexpr size_t kSlcanTxBytes = 1024;  // ~40 frames of 8 bytes

struct SlcanCounters {
  uint64_t ok_answers = 0;      // "\r"
  uint64_t error_answers = 0;   // "\a"
  uint64_t tx_acks = 0;         // "z\r" / "Z\r"
  uint64_t unanswered = 0;      // open-time commands without an answer
  uint64_t status_replies = 0;  // "Fxx"
  uint8_t last_status = 0;
};

class SlcanBus final : public CanBus {
 public:
  SlcanBus(const char* device_path, const FilterList& filters = FilterList::all(),
           const SlcanOptions& options = {});
  ~SlcanBus();

  Status open();
  // Sends "C\r" (best effort) and closes the device.
  void close();
  bool isOpen() const { return fd_ >= 0; }
  int fd() const { return fd_; }

  Status send(const CanFrame& frame) override;
  bool receive(CanFrame& frame) override;
  PollResult poll(int64_t now_ns, int64_t deadline_ns) override;
  const char* name() const override { return path_; }

  // Queues "F\r"; the "Fxx" answer updates state() during a later poll().
  Status requestStatus();
  const SlcanCounters& slcanCounters() const { return slcan_; }
  // Text of the last V/v/N reply ("" when none).
  const char* adapterText() const { return text_; }
  size_t txPendingBytes() const { return tx_len_; }

 private:
  enum class Answer { kOk, kError, kNone, kDown };
  // Open-time command: write all of cmd, wait for "\r"/"\a" or the timeout.
  Answer command(const char* cmd);
  bool writeAllBlocking(const char* s, size_t n);
  // Appends bytes to the tx buffer; false when they do not fit.
  bool queueBytes(const char* s, size_t n);
  void flushTx();
  // Reads and parses what the tty has (bounded by the rx queue's room).
  // Returns false when the device vanished.
  bool readInput();
  void handle(const slcan::Event& ev);
  void vanish(const char* what, int e);

  char path_[64];
  FilterList filters_;
  SlcanOptions options_;
  int fd_ = -1;
  slcan::Parser parser_;
  SpscQueue<CanFrame, kSlcanRxQueue> rx_;
  char tx_[kSlcanTxBytes];
  size_t tx_len_ = 0;
  SlcanCounters slcan_;
  char text_[slcan::kMaxLine + 1] = {0};
  // Timestamp unwrapping.
  bool have_stamp_ = false;
  uint16_t last_stamp_ = 0;
  int64_t stamp_wraps_ = 0;
  // Last answer seen (for command()).
  slcan::EventKind last_answer_ = slcan::EventKind::kNone;
};

}  // namespace omnileap::can
