#include "drivers/canlog/candump_line.hpp"

#include <cstring>

namespace omnileap::canlog {

namespace {

constexpr uint64_t kMaxSec = 9223372035ull;  // sec * 1e9 + 999999999 still fits int64
constexpr size_t kMaxPad = 64;
constexpr char kHex[] = "0123456789ABCDEF";

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}
bool isDigit(char c) { return c >= '0' && c <= '9'; }

// Bounded writer: every put checks the capacity; ok() false once it overflowed.
struct Out {
  char* buf;
  size_t cap;
  size_t n = 0;
  bool overflow = false;
  void put(char c) {
    if (n + 1 < cap) buf[n++] = c;
    else overflow = true;
  }
  void hex(uint32_t v, int digits) {
    for (int k = digits - 1; k >= 0; --k) put(kHex[(v >> (4 * k)) & 0xFu]);
  }
  void dec(uint64_t v, int width) {
    char tmp[24];
    int k = 0;
    do {
      tmp[k++] = char('0' + int(v % 10u));
      v /= 10u;
    } while (v != 0 && k < 24);
    for (int w = k; w < width; ++w) put('0');
    while (k > 0) put(tmp[--k]);
  }
};

}  // namespace

const char* parseErrorMessage(ParseError e) {
  switch (e) {
    case ParseError::kOk: return "ok";
    case ParseError::kComment: return "comment line (does not start with '(')";
    case ParseError::kBadTimestamp: return "bad timestamp: expected (seconds.fraction) in decimal digits";
    case ParseError::kBadFraction: return "bad timestamp: fraction must have exactly 6 or 9 digits";
    case ParseError::kTimestampRange: return "timestamp out of range (seconds above 9223372035)";
    case ParseError::kBadInterface: return "bad interface name: expected 1-16 printable characters between spaces";
    case ParseError::kBadId: return "bad CAN identifier: expected 3 (standard) or 8 (extended) hex digits and '#'";
    case ParseError::kIdRange: return "CAN identifier out of range (3-digit ID above 7FF or 8-digit ID flag bits)";
    case ParseError::kCanFd: return "CAN FD frame (##) is not supported";
    case ParseError::kBadData: return "bad data: expected pairs of hex digits, optionally separated by '.'";
    case ParseError::kTooManyBytes: return "more than 8 data bytes";
    case ParseError::kBadLen8Dlc: return "bad len8_dlc suffix: _9.._F allowed only after 8 data bytes";
    case ParseError::kBadRemote: return "bad remote frame: length must be 0-8 and error frames cannot be remote";
    case ParseError::kTrailing: return "unexpected characters after the frame (only \" T\" or \" R\" allowed)";
    case ParseError::kLineTooLong: return "line too long";
  }
  return "unknown error";
}

ParseError parseCandumpLine(const char* s, size_t len, LogRecord& out, size_t* error_column) {
  size_t i = 0;
  auto fail = [&](ParseError e) {
    if (error_column) *error_column = i;
    return e;
  };
  if (len > 0 && s[len - 1] == '\r') --len;  // DOS line end
  if (len == 0 || s[0] != '(') return fail(ParseError::kComment);
  ++i;

  // (seconds.fraction)
  uint64_t sec = 0;
  size_t sd = 0;
  while (i < len && isDigit(s[i])) {
    if (sec > kMaxSec) return fail(ParseError::kTimestampRange);
    sec = sec * 10u + uint64_t(s[i] - '0');
    ++i;
    ++sd;
  }
  if (sd == 0 || i >= len || s[i] != '.') return fail(ParseError::kBadTimestamp);
  if (sec > kMaxSec || sd > 24) return fail(ParseError::kTimestampRange);
  ++i;
  uint32_t frac = 0;
  size_t fd = 0;
  while (i < len && isDigit(s[i])) {
    if (fd < 9) frac = frac * 10u + uint32_t(s[i] - '0');
    ++i;
    ++fd;
  }
  if (fd == 0 || i >= len || s[i] != ')') return fail(ParseError::kBadTimestamp);
  if (fd != 6 && fd != 9) return fail(ParseError::kBadFraction);
  ++i;

  // " ifname "
  size_t spaces = 0;
  while (i < len && s[i] == ' ') {
    ++i;
    ++spaces;
  }
  if (spaces == 0 || spaces > kMaxPad + 1) return fail(ParseError::kBadInterface);
  const size_t if_start = i;
  while (i < len && s[i] > ' ' && s[i] < 0x7F) ++i;
  const size_t if_len = i - if_start;
  if (if_len == 0 || if_len > kMaxIfName || i >= len || s[i] != ' ') return fail(ParseError::kBadInterface);
  while (i < len && s[i] == ' ') ++i;

  // identifier
  const size_t id_start = i;
  uint32_t id = 0;
  while (i < len && i - id_start < 9 && hexValue(s[i]) >= 0) {
    id = (id << 4) | uint32_t(hexValue(s[i]));
    ++i;
  }
  const size_t id_len = i - id_start;
  if (i >= len || s[i] != '#' || (id_len != 3 && id_len != 8)) return fail(ParseError::kBadId);
  can::CanFrame f;
  if (id_len == 3) {
    if (id > can::kStdIdMask) {
      i = id_start;
      return fail(ParseError::kIdRange);
    }
    f.id = id;
  } else {
    if (id & ~(kCanErrFlag | can::kExtIdMask)) {
      i = id_start;
      return fail(ParseError::kIdRange);
    }
    f.error = (id & kCanErrFlag) != 0;
    f.extended = !f.error;
    f.id = id & can::kExtIdMask;
  }
  ++i;  // '#'
  if (i < len && s[i] == '#') return fail(ParseError::kCanFd);

  uint8_t len8 = 0;
  auto parseLen8 = [&](uint8_t nbytes) -> bool {
    if (i < len && s[i] == '_') {
      if (nbytes != 8 || i + 1 >= len) return false;
      const int v = hexValue(s[i + 1]);
      if (v < 9) return false;
      len8 = uint8_t(v);
      i += 2;
    }
    return true;
  };

  if (i < len && (s[i] == 'R' || s[i] == 'r')) {
    if (f.error) return fail(ParseError::kBadRemote);
    ++i;
    f.rtr = true;
    f.dlc = 0;
    if (i < len && isDigit(s[i])) {
      if (s[i] > '8') return fail(ParseError::kBadRemote);
      f.dlc = uint8_t(s[i] - '0');
      ++i;
    }
    if (!parseLen8(f.dlc)) return fail(ParseError::kBadLen8Dlc);
  } else {
    uint8_t n = 0;
    while (i < len && s[i] != ' ' && s[i] != '_') {
      if (s[i] == '.') {
        // only between two bytes
        if (n == 0 || i + 1 >= len || hexValue(s[i + 1]) < 0) return fail(ParseError::kBadData);
        ++i;
      }
      const int hi = hexValue(s[i]);
      if (hi < 0) return fail(ParseError::kBadData);
      if (i + 1 >= len || hexValue(s[i + 1]) < 0) {
        ++i;
        return fail(ParseError::kBadData);
      }
      if (n == 8) return fail(ParseError::kTooManyBytes);
      f.data[n++] = uint8_t((hi << 4) | hexValue(s[i + 1]));
      i += 2;
    }
    f.dlc = n;
    if (!parseLen8(n)) return fail(ParseError::kBadLen8Dlc);
  }

  char dir = 0;
  if (i < len) {
    if (i + 2 == len && s[i] == ' ' && (s[i + 1] == 'T' || s[i + 1] == 'R')) {
      dir = s[i + 1];
      i = len;
    } else {
      return fail(ParseError::kTrailing);
    }
  }

  out.sec = sec;
  out.frac = frac;
  out.frac_digits = uint8_t(fd);
  out.sec_digits = uint8_t(sd);
  out.if_pad = uint8_t(spaces - 1);
  std::memcpy(out.ifname, s + if_start, if_len);
  out.ifname[if_len] = '\0';
  f.timestamp_ns = int64_t(sec) * 1000000000LL + int64_t(fd == 6 ? uint64_t(frac) * 1000u : uint64_t(frac));
  out.frame = f;
  out.len8_dlc = len8;
  out.direction = dir;
  return ParseError::kOk;
}

size_t formatCandumpLine(const LogRecord& r, char* buf, size_t cap) {
  if (cap == 0) return 0;
  const can::CanFrame& f = r.frame;
  const uint32_t frac_limit = r.frac_digits == 9 ? 1000000000u : 1000000u;
  if (!f.valid() || (r.frac_digits != 6 && r.frac_digits != 9) || r.frac >= frac_limit || r.ifname[0] == '\0' ||
      (f.error && f.rtr) || (r.len8_dlc != 0 && (r.len8_dlc < 9 || r.len8_dlc > 15 || f.dlc != 8)) ||
      r.if_pad > kMaxPad) {
    buf[0] = '\0';
    return 0;
  }
  Out o{buf, cap};
  o.put('(');
  o.dec(r.sec, r.sec_digits);
  o.put('.');
  o.dec(r.frac, r.frac_digits);
  o.put(')');
  for (size_t k = 0; k <= r.if_pad; ++k) o.put(' ');
  for (size_t k = 0; k < kMaxIfName && r.ifname[k]; ++k) o.put(r.ifname[k]);
  o.put(' ');
  if (f.error) o.hex(f.id | kCanErrFlag, 8);
  else if (f.extended) o.hex(f.id, 8);
  else o.hex(f.id, 3);
  o.put('#');
  if (f.rtr) {
    o.put('R');
    if (f.dlc) o.put(char('0' + f.dlc));
  } else {
    for (int k = 0; k < f.dlc; ++k) o.hex(f.data[k], 2);
  }
  if (r.len8_dlc) {
    o.put('_');
    o.put(kHex[r.len8_dlc]);
  }
  if (r.direction == 'T' || r.direction == 'R') {
    o.put(' ');
    o.put(r.direction);
  }
  if (o.overflow) {
    buf[0] = '\0';
    return 0;
  }
  buf[o.n] = '\0';
  return o.n;
}

bool sameRecord(const LogRecord& a, const LogRecord& b) {
  return a.sec == b.sec && a.frac == b.frac && a.frac_digits == b.frac_digits && a.sec_digits == b.sec_digits &&
         a.if_pad == b.if_pad && std::strncmp(a.ifname, b.ifname, kMaxIfName + 1) == 0 &&
         a.frame.sameContent(b.frame) && a.frame.timestamp_ns == b.frame.timestamp_ns && a.len8_dlc == b.len8_dlc &&
         a.direction == b.direction;
}

bool setInterface(LogRecord& r, const char* name) {
  size_t k = 0;
  for (; k < kMaxIfName && name[k]; ++k) r.ifname[k] = name[k];
  r.ifname[k] = '\0';
  return name[k] == '\0';
}

}  // namespace omnileap::canlog
