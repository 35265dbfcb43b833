// The adapter side of an SLCAN (Lawicel ASCII) USB-CAN adapter on a
// pseudo-terminal, so SlcanBus can be tested, and the HIL model can appear
// as a USB-CAN adapter, without hardware. The emulator owns the pty master;
// the host opens slavePath() like /dev/ttyACM0.
//
// Host -> adapter: "Sn" (0..8), "sxxyy", "O", "L", "C", "F", "V", "v", "N",
// "Zn", "Mxxxxxxxx", "mxxxxxxxx" answered "\r" (or "Fxx\r", "Vhhff\r", ...),
// "\a" when not allowed in the current state (config while open, O while
// open, C while closed, frames while closed or listen-only); t/T/r/R frames
// are put on the emulator's CAN side (canReceive()) and answered "z\r"/"Z\r"
// (Lawicel) or "\r" (options). With answer_commands = false it behaves like
// CANable firmware: no answers at all.
// Adapter -> host: canSend() frames as t/T/r/R lines (with a 4-digit ms
// stamp after Z1), injectRaw() bytes (garbage), all through one output
// buffer that pump() writes, one byte per call in byte_at_a_time mode.
// hangUp() closes the master: the host sees a vanished device.
// Single-threaded: the test calls pump() between the host's calls. No heap.
#pragma once

#include <cstddef>
#include <cstdint>

#include "drivers/can/can_frame.hpp"
#include "drivers/can/spsc_queue.hpp"

namespace omnileap::hil {

struct SlcanEmulatorOptions {
  bool answer_commands = true;  // false: CANable-style, never answers
  bool tx_ack_z = true;         // answer host frames with z\r / Z\r (else \r)
  bool byte_at_a_time = false;  // pump() writes one output byte per call
};

struct SlcanEmulatorCounters {
  uint64_t commands = 0;         // lines handled (frames included)
  uint64_t refused = 0;          // answered \a
  uint64_t frames_from_host = 0;
  uint64_t frames_to_host = 0;
  uint64_t dropped_to_host = 0;  // canSend() while closed or output full
};

class SlcanAdapterEmulator {
 public:
  explicit SlcanAdapterEmulator(const SlcanEmulatorOptions& options = {});
  ~SlcanAdapterEmulator();
  SlcanAdapterEmulator(const SlcanAdapterEmulator&) = delete;
  SlcanAdapterEmulator& operator=(const SlcanAdapterEmulator&) = delete;

  // Creates the pty pair (raw mode). False with error() on failure.
  bool start();
  const char* slavePath() const { return slave_path_; }
  const char* error() const { return error_; }

  // Reads and answers everything the host wrote, then writes pending output
  // (all of it, or one byte in byte_at_a_time mode). False after hangUp().
  bool pump();
  // pump() until the output buffer is empty and no host input is waiting,
  // at most max_calls times.
  void pumpAll(int max_calls = 100000);

  // CAN side. canSend: a frame on the bus -> the host (false, counted, when
  // the channel is closed or the output buffer is full). timestamp_ms is
  // used when timestamps are on (Z1); -1 -> 0.
  bool canSend(const can::CanFrame& f, int timestamp_ms = -1);
  // Frames the host transmitted.
  bool canReceive(can::CanFrame& f) { return from_host_.pop(f); }
  // Raw bytes to the host (garbage, partial lines, odd answers).
  bool injectRaw(const char* bytes, size_t n);
  // Flags the next "F" answers with (cleared after being read, as Lawicel does).
  void setStatusFlags(uint8_t flags) { status_flags_ = flags; }
  // Closes the master: the host's reads return EOF/EIO.
  void hangUp();

  bool channelOpen() const { return open_; }
  bool listenOnly() const { return listen_only_; }
  int bitrateCode() const { return bitrate_code_; }
  bool timestamps() const { return timestamps_; }
  size_t pendingOutput() const { return out_len_ - out_pos_; }
  const SlcanEmulatorCounters& counters() const { return counters_; }
  void setOptions(const SlcanEmulatorOptions& o) { options_ = o; }

 private:
  void handleLine(const char* line, size_t n);
  void answer(const char* s, size_t n);
  void ok() { answer("\r", 1); }
  void refuse();

  SlcanEmulatorOptions options_;
  int master_ = -1;
  int slave_ = -1;
  char slave_path_[64] = {0};
  char error_[128] = {0};
  char line_[128];
  size_t line_len_ = 0;
  bool line_overflow_ = false;
  char out_[4096];
  size_t out_len_ = 0, out_pos_ = 0;
  bool open_ = false, listen_only_ = false, timestamps_ = false;
  int bitrate_code_ = -1;
  uint8_t status_flags_ = 0;
  can::SpscQueue<can::CanFrame, 256> from_host_;
  SlcanEmulatorCounters counters_;
};

}  // namespace omnileap::hil
