// A classic CAN frame (CAN 2.0A/B): 11- or 29-bit identifier, RTR, DLC 0..8,
// error-frame flag and a receive timestamp. Used by every bus and protocol in
// drivers/ and by the HIL; no heap, trivially copyable.
#pragma once

#include <cstdint>
#include <cstring>

namespace omnileap::can {

inline constexpr uint32_t kStdIdMask = 0x7FFu;
inline constexpr uint32_t kExtIdMask = 0x1FFFFFFFu;

struct CanFrame {
  uint32_t id = 0;        // 11-bit (standard) or 29-bit (extended) identifier, no flag bits
  uint8_t dlc = 0;        // 0..8 (for RTR: the requested length)
  bool extended = false;  // 29-bit identifier
  bool rtr = false;       // remote transmission request (no data)
  bool error = false;     // error frame: id holds the SocketCAN error class bits (CAN_ERR_*)
  uint8_t data[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  int64_t timestamp_ns = 0;  // receive time (kernel or adapter stamp), 0 when unknown

  // Same frame on the wire (timestamp not compared).
  bool sameContent(const CanFrame& o) const {
    return id == o.id && dlc == o.dlc && extended == o.extended && rtr == o.rtr && error == o.error &&
           (rtr || std::memcmp(data, o.data, dlc) == 0);
  }
  // Well-formed: identifier fits its width, dlc <= 8.
  bool valid() const {
    if (dlc > 8) return false;
    if (error) return id <= kExtIdMask;
    return extended ? id <= kExtIdMask : id <= kStdIdMask;
  }
};

inline CanFrame makeFrame(uint32_t id, const uint8_t* bytes, uint8_t len) {
  CanFrame f;
  f.id = id;
  f.dlc = len;
  if (len > 8) len = 8;
  std::memcpy(f.data, bytes, len);
  return f;
}

}  // namespace omnileap::can
