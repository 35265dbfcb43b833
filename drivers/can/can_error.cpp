#include "drivers/can/can_error.hpp"

#include <cstdio>

namespace omnileap::can {

ErrorInfo decodeErrorFrame(uint32_t classes, const uint8_t data[8], uint8_t dlc) {
  ErrorInfo e;
  e.classes = classes;
  const uint8_t n = dlc > 8 ? 8 : dlc;
  // Reads byte i, noting when a present class needs a byte the frame lacks.
  auto byte = [&](int i) -> uint8_t {
    if (i < n) return data[i];
    e.short_frame = true;
    return 0;
  };
  e.unknown_classes = (classes & ~err::kAllClasses & err::kErrMask) != 0;
  e.tx_timeout = classes & err::kTxTimeout;
  if (classes & err::kLostArb) {
    e.lost_arbitration = true;
    e.arbitration_bit = byte(0);
  }
  if (classes & err::kCrtl) {
    e.controller = true;
    const uint8_t c = byte(1);
    e.rx_overflow = c & err::kCrtlRxOverflow;
    e.tx_overflow = c & err::kCrtlTxOverflow;
    e.rx_warning = c & err::kCrtlRxWarning;
    e.tx_warning = c & err::kCrtlTxWarning;
    e.rx_passive = c & err::kCrtlRxPassive;
    e.tx_passive = c & err::kCrtlTxPassive;
    e.back_to_active = c & err::kCrtlActive;
  }
  if (classes & err::kProt) {
    e.protocol = true;
    e.prot_type = byte(2);
    e.prot_location = byte(3);
  }
  if (classes & err::kTrx) {
    e.transceiver = true;
    e.trx_status = byte(4);
  }
  e.no_ack = classes & err::kAck;
  e.bus_off = classes & err::kBusOff;
  e.bus_error = classes & err::kBusError;
  e.restarted = classes & err::kRestarted;
  if (classes & err::kCnt) {
    e.has_counters = true;
    e.tx_errors = byte(6);
    e.rx_errors = byte(7);
  }
  return e;
}

BusState stateAfter(BusState prev, const ErrorInfo& e) {
  if (e.bus_off) return BusState::kBusOff;
  if (e.restarted || e.back_to_active) return BusState::kActive;
  if (e.rx_passive || e.tx_passive) return BusState::kPassive;
  if (e.rx_warning || e.tx_warning) return BusState::kWarning;
  if (e.has_counters && prev != BusState::kStopped && prev != BusState::kBusOff) {
    const int worst = e.tx_errors > e.rx_errors ? e.tx_errors : e.rx_errors;
    if (worst >= err::kPassiveLimit) return BusState::kPassive;
    if (worst >= err::kWarningLimit) return BusState::kWarning;
    return BusState::kActive;
  }
  return prev;
}

size_t describeError(const ErrorInfo& e, char* out, size_t cap) {
  if (cap == 0) return 0;
  size_t len = 0;
  out[0] = '\0';
  auto put = [&](const char* s) {
    const int w = std::snprintf(out + len, cap - len, "%s%s", len ? " " : "", s);
    if (w > 0) len += static_cast<size_t>(w);
    if (len >= cap) len = cap - 1;
  };
  if (e.bus_off) put("bus-off");
  if (e.restarted) put("restarted");
  if (e.tx_timeout) put("tx-timeout");
  if (e.lost_arbitration) put("lost-arbitration");
  if (e.controller) {
    put("controller:");
    if (e.rx_overflow) put("rx-overflow");
    if (e.tx_overflow) put("tx-overflow");
    if (e.rx_warning) put("rx-warning");
    if (e.tx_warning) put("tx-warning");
    if (e.rx_passive) put("rx-passive");
    if (e.tx_passive) put("tx-passive");
    if (e.back_to_active) put("active");
  }
  if (e.protocol) {
    put("protocol:");
    if (e.prot_type & err::kProtBit) put("bit");
    if (e.prot_type & err::kProtForm) put("form");
    if (e.prot_type & err::kProtStuff) put("stuff");
    if (e.prot_type & err::kProtBit0) put("bit0");
    if (e.prot_type & err::kProtBit1) put("bit1");
    if (e.prot_type & err::kProtOverload) put("overload");
    if (e.prot_type & err::kProtActive) put("active-error");
    if (e.prot_type & err::kProtTx) put("on-tx");
  }
  if (e.transceiver) put("transceiver");
  if (e.no_ack) put("no-ack");
  if (e.bus_error) put("bus-error");
  if (e.has_counters) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "tec=%u rec=%u", unsigned(e.tx_errors), unsigned(e.rx_errors));
    put(buf);
  }
  if (e.unknown_classes) put("unknown-class");
  return len;
}

}  // namespace omnileap::can
