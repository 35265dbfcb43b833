// SLCAN (Lawicel ASCII) codec: pure functions and a small incremental
// parser, no I/O, no heap, so it can be unit-tested and fuzzed on its own.
//
// Wire format (adapter -> host), every PDU ends with '\r':
//   tiiiLdd..[ssss]   standard data frame: 3 hex id, 1 digit DLC 0-8, 2 hex per byte
//   TiiiiiiiiLdd..[ssss]  extended data frame: 8 hex id
//   riiiL[ssss] / RiiiiiiiiL[ssss]   remote frames (L = requested length, no data)
//   ssss = optional adapter timestamp (after Z1): 4 hex digits, ms 0000-EA5F
//   "\r" = OK, "\a" (BEL) = error, "z\r"/"Z\r" = tx ack (Lawicel family),
//   "Fxx\r" = status flags, "V..."/"v..."/"N..." = version / serial text.
// Hex is accepted in either case and written in upper case.
//
// Parser API (stable; used by SlcanBus, the adapter emulator and the fuzzer):
//   slcan::Parser p; slcan::Event ev;
//   while (n > 0) { size_t used = p.feed(bytes, n, ev); bytes += used; n -= used;
//                   if (ev.kind != slcan::EventKind::kNone) handle(ev); }
// feed() consumes bytes up to and including the end of one PDU and reports
// it in ev (kind kNone when the input ended mid-PDU: the partial PDU is kept
// for the next call). It may return 0 only when it reports a pending event
// (kind != kNone), so the loop above always terminates.
// Garbage: a line that is not a valid PDU gives one kMalformed event at its
// terminator; a frame start (t/T/r/R) inside a non-text line cuts the
// garbage before it (kMalformed, kCut) so the frame that follows is kept;
// lines longer than kMaxLine are reported once (kTooLong) at their end.
#pragma once

#include <cstddef>
#include <cstdint>

#include "drivers/can/can_frame.hpp"

namespace omnileap::slcan {

inline constexpr size_t kMaxLine = 64;            // longest PDU kept (frames need <= 30)
inline constexpr size_t kMaxFrameLine = 31;       // "T" + 8 + 1 + 16 + 4 + '\r'
inline constexpr uint16_t kMaxTimestampMs = 0xEA5F;  // adapter ms counter wraps at 60000
inline constexpr uint32_t kTimestampWrapMs = 60000;

enum class EventKind : uint8_t {
  kNone,       // input ended mid-PDU
  kFrame,      // ev.frame (+ ev.has_timestamp, ev.timestamp_ms)
  kOk,         // "\r"
  kError,      // "\a"
  kTxAck,      // "z\r" or "Z\r" (ev.ack_extended for 'Z')
  kStatus,     // "Fxx\r": ev.status
  kText,       // "V...", "v...", "N..." replies: ev.text
  kMalformed,  // ev.why, ev.text = the (first kMaxLine chars of the) line
};

enum class Malformed : uint8_t {
  kNone,
  kBadLength,     // wrong number of characters for the DLC (with or without stamp)
  kBadHex,        // non-hex character in id, data or stamp
  kBadDlc,        // DLC not a digit 0-8
  kIdRange,       // standard id > 0x7FF or extended id > 0x1FFFFFFF
  kBadTimestamp,  // stamp > 0xEA5F
  kTooLong,       // line longer than kMaxLine
  kUnknown,       // line starts with an unknown character
  kCut,           // garbage ended by the start of a new frame, or by BEL
};

const char* malformedName(Malformed m);

struct Event {
  EventKind kind = EventKind::kNone;
  can::CanFrame frame;
  bool has_timestamp = false;
  uint16_t timestamp_ms = 0;
  bool ack_extended = false;
  uint8_t status = 0;
  Malformed why = Malformed::kNone;
  uint8_t text_len = 0;
  char text[kMaxLine + 1] = {0};  // NUL-terminated, without the terminator
};

// Status flag bits of the "F" reply (Lawicel / CAN232).
namespace status {
inline constexpr uint8_t kRxFifoFull = 0x01;
inline constexpr uint8_t kTxFifoFull = 0x02;
inline constexpr uint8_t kErrorWarning = 0x04;
inline constexpr uint8_t kDataOverrun = 0x08;
inline constexpr uint8_t kErrorPassive = 0x20;
inline constexpr uint8_t kArbitrationLost = 0x40;
inline constexpr uint8_t kBusError = 0x80;
}  // namespace status

class Parser {
 public:
  size_t feed(const uint8_t* data, size_t n, Event& ev);
  void reset();
  bool midLine() const { return len_ > 0 || overflow_; }
  bool hasPending() const { return pending_error_; }

 private:
  void finishLine(Event& ev);
  void reportLine(Event& ev, Malformed why);
  bool textLine() const;

  char buf_[kMaxLine];
  size_t len_ = 0;
  bool overflow_ = false;
  bool pending_error_ = false;
};

// Parses one frame PDU without its '\r' (first char t/T/r/R). Returns
// kNone and fills f (timestamp_ns untouched = 0), has_ts, ts_ms on success.
Malformed parseFrameLine(const char* line, size_t len, can::CanFrame& f, bool& has_ts, uint16_t& ts_ms);

// Writes the PDU of f including '\r' (with a stamp when 0 <= timestamp_ms <=
// kMaxTimestampMs). Returns its length, or 0 when f is not valid(), is an
// error frame, or cap is too small. Never writes a terminating NUL.
size_t formatFrame(const can::CanFrame& f, char* out, size_t cap, int timestamp_ms = -1);

// "Sn\r" for a Lawicel bit-rate code 0..8; 0 when out of range or cap < 3.
size_t formatBitrate(int code, char* out, size_t cap);
// Lawicel / Linux slcan table: 10k 20k 50k 100k 125k 250k 500k 800k 1M ->
// code 0..8; -1 for any other rate. (CANable firmware: S7 = 750k.)
int bitrateCode(uint32_t bits_per_s);
uint32_t bitrateOf(int code);  // inverse; 0 for a bad code

// Value of one hex digit, or -1.
inline int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

}  // namespace omnileap::slcan
