// SocketCAN error frames decoded into flags, as a pure function so it can be
// tested on constructed frames and shared by every bus. The constants are
// the values of <linux/can/error.h> (the unit test checks them against that
// header); they are repeated here so the decoder builds and fuzzes anywhere.
// An error frame arrives as CanFrame{error = true, id = class bits, data}.
#pragma once

#include <cstddef>
#include <cstdint>

#include "drivers/can/can_bus.hpp"
#include "drivers/can/can_frame.hpp"

namespace omnileap::can {

namespace err {
// Error classes (frame id).
inline constexpr uint32_t kTxTimeout = 0x001;
inline constexpr uint32_t kLostArb = 0x002;    // data[0] = bit number
inline constexpr uint32_t kCrtl = 0x004;       // data[1] = controller flags below
inline constexpr uint32_t kProt = 0x008;       // data[2] = type, data[3] = location
inline constexpr uint32_t kTrx = 0x010;        // data[4] = transceiver status
inline constexpr uint32_t kAck = 0x020;        // no ACK on transmission
inline constexpr uint32_t kBusOff = 0x040;
inline constexpr uint32_t kBusError = 0x080;
inline constexpr uint32_t kRestarted = 0x100;  // controller restarted after bus-off
inline constexpr uint32_t kCnt = 0x200;        // data[6] = tx, data[7] = rx error counter
inline constexpr uint32_t kAllClasses = 0x3FF;
inline constexpr uint32_t kErrMask = 0x1FFFFFFF;  // CAN_ERR_MASK: every class
// data[1], controller problems.
inline constexpr uint8_t kCrtlRxOverflow = 0x01;
inline constexpr uint8_t kCrtlTxOverflow = 0x02;
inline constexpr uint8_t kCrtlRxWarning = 0x04;
inline constexpr uint8_t kCrtlTxWarning = 0x08;
inline constexpr uint8_t kCrtlRxPassive = 0x10;
inline constexpr uint8_t kCrtlTxPassive = 0x20;
inline constexpr uint8_t kCrtlActive = 0x40;  // back to error-active
// data[2], protocol violation type.
inline constexpr uint8_t kProtBit = 0x01;
inline constexpr uint8_t kProtForm = 0x02;
inline constexpr uint8_t kProtStuff = 0x04;
inline constexpr uint8_t kProtBit0 = 0x08;
inline constexpr uint8_t kProtBit1 = 0x10;
inline constexpr uint8_t kProtOverload = 0x20;
inline constexpr uint8_t kProtActive = 0x40;
inline constexpr uint8_t kProtTx = 0x80;
// Fault-confinement thresholds of the error counters (ISO 11898-1).
inline constexpr int kWarningLimit = 96;
inline constexpr int kPassiveLimit = 128;
}  // namespace err

struct ErrorInfo {
  uint32_t classes = 0;          // raw class bits
  bool tx_timeout = false;
  bool lost_arbitration = false;
  uint8_t arbitration_bit = 0;   // valid when lost_arbitration
  bool controller = false;       // CRTL class present
  bool rx_overflow = false, tx_overflow = false;
  bool rx_warning = false, tx_warning = false;
  bool rx_passive = false, tx_passive = false;
  bool back_to_active = false;
  bool protocol = false;         // PROT class present
  uint8_t prot_type = 0;         // err::kProt* bits
  uint8_t prot_location = 0;     // raw CAN_ERR_PROT_LOC_* code
  bool transceiver = false;
  uint8_t trx_status = 0;
  bool no_ack = false;
  bool bus_off = false;
  bool bus_error = false;
  bool restarted = false;
  bool has_counters = false;     // CNT class, or counters present with CRTL (drivers fill them)
  uint8_t tx_errors = 0, rx_errors = 0;
  bool unknown_classes = false;  // bits above err::kAllClasses
  bool short_frame = false;      // class needs a data byte beyond dlc (decoded as 0)
};

// Decodes the error classes and data bytes of an error frame. Bytes at or
// beyond dlc read as zero (short_frame is set when a present class needed one).
ErrorInfo decodeErrorFrame(uint32_t classes, const uint8_t data[8], uint8_t dlc);
inline ErrorInfo decodeErrorFrame(const CanFrame& f) { return decodeErrorFrame(f.id, f.data, f.dlc); }

// Controller state after an error indication: bus-off wins, then restarted /
// back-to-active, passive, warning; with only error counters, the ISO
// thresholds. Otherwise the state is unchanged (a stopped bus stays stopped).
BusState stateAfter(BusState prev, const ErrorInfo& e);

// One-line text such as "bus-off" or "controller: rx-passive tx-warning";
// returns the length written (truncated to cap - 1, always terminated).
size_t describeError(const ErrorInfo& e, char* out, size_t cap);

}  // namespace omnileap::can
