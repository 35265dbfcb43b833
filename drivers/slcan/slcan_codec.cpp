#include "drivers/slcan/slcan_codec.hpp"

namespace omnileap::slcan {

namespace {

constexpr char kHex[] = "0123456789ABCDEF";
constexpr uint32_t kRates[9] = {10000, 20000, 50000, 100000, 125000, 250000, 500000, 800000, 1000000};

bool isFrameStart(char c) { return c == 't' || c == 'T' || c == 'r' || c == 'R'; }

// Parses n hex digits; false on a non-hex character.
bool parseHex(const char* s, size_t n, uint32_t& v) {
  v = 0;
  for (size_t i = 0; i < n; ++i) {
    const int d = hexValue(s[i]);
    if (d < 0) return false;
    v = (v << 4) | static_cast<uint32_t>(d);
  }
  return true;
}

}  // namespace

const char* malformedName(Malformed m) {
  switch (m) {
    case Malformed::kNone: return "ok";
    case Malformed::kBadLength: return "wrong length for the DLC";
    case Malformed::kBadHex: return "non-hex digit";
    case Malformed::kBadDlc: return "DLC not 0-8";
    case Malformed::kIdRange: return "identifier out of range";
    case Malformed::kBadTimestamp: return "timestamp above 0xEA5F";
    case Malformed::kTooLong: return "line too long";
    case Malformed::kUnknown: return "unknown line";
    case Malformed::kCut: return "garbage before a frame or BEL";
  }
  return "?";
}

Malformed parseFrameLine(const char* line, size_t len, can::CanFrame& f, bool& has_ts, uint16_t& ts_ms) {
  if (len == 0 || !isFrameStart(line[0])) return Malformed::kUnknown;
  const char kind = line[0];
  const bool ext = kind == 'T' || kind == 'R';
  const bool rtr = kind == 'r' || kind == 'R';
  const size_t id_len = ext ? 8 : 3;
  if (len < 1 + id_len + 1) return Malformed::kBadLength;
  uint32_t id;
  if (!parseHex(line + 1, id_len, id)) return Malformed::kBadHex;
  if (id > (ext ? can::kExtIdMask : can::kStdIdMask)) return Malformed::kIdRange;
  const char dc = line[1 + id_len];
  if (dc < '0' || dc > '8') return Malformed::kBadDlc;
  const uint8_t dlc = static_cast<uint8_t>(dc - '0');
  const size_t head = 1 + id_len + 1;
  const size_t data_len = rtr ? 0 : 2u * dlc;
  const size_t rest = len - head;
  if (rest != data_len && rest != data_len + 4) return Malformed::kBadLength;
  can::CanFrame g;
  g.id = id;
  g.dlc = dlc;
  g.extended = ext;
  g.rtr = rtr;
  for (size_t i = 0; i < data_len / 2; ++i) {
    uint32_t b;
    if (!parseHex(line + head + 2 * i, 2, b)) return Malformed::kBadHex;
    g.data[i] = static_cast<uint8_t>(b);
  }
  bool stamped = false;
  uint32_t ts = 0;
  if (rest == data_len + 4) {
    if (!parseHex(line + head + data_len, 4, ts)) return Malformed::kBadHex;
    if (ts > kMaxTimestampMs) return Malformed::kBadTimestamp;
    stamped = true;
  }
  f = g;
  has_ts = stamped;
  ts_ms = static_cast<uint16_t>(ts);
  return Malformed::kNone;
}

size_t formatFrame(const can::CanFrame& f, char* out, size_t cap, int timestamp_ms) {
  if (!f.valid() || f.error) return 0;
  const bool stamp = timestamp_ms >= 0 && timestamp_ms <= kMaxTimestampMs;
  const size_t id_len = f.extended ? 8 : 3;
  const size_t need = 1 + id_len + 1 + (f.rtr ? 0u : 2u * f.dlc) + (stamp ? 4u : 0u) + 1;
  if (cap < need) return 0;
  size_t k = 0;
  out[k++] = f.rtr ? (f.extended ? 'R' : 'r') : (f.extended ? 'T' : 't');
  for (size_t i = 0; i < id_len; ++i) out[k++] = kHex[(f.id >> (4 * (id_len - 1 - i))) & 0xF];
  out[k++] = static_cast<char>('0' + f.dlc);
  if (!f.rtr)
    for (uint8_t i = 0; i < f.dlc; ++i) {
      out[k++] = kHex[f.data[i] >> 4];
      out[k++] = kHex[f.data[i] & 0xF];
    }
  if (stamp)
    for (int s = 12; s >= 0; s -= 4) out[k++] = kHex[(timestamp_ms >> s) & 0xF];
  out[k++] = '\r';
  return k;
}

size_t formatBitrate(int code, char* out, size_t cap) {
  if (code < 0 || code > 8 || cap < 3) return 0;
  out[0] = 'S';
  out[1] = static_cast<char>('0' + code);
  out[2] = '\r';
  return 3;
}

int bitrateCode(uint32_t bits_per_s) {
  for (int i = 0; i < 9; ++i)
    if (kRates[i] == bits_per_s) return i;
  return -1;
}

uint32_t bitrateOf(int code) { return code >= 0 && code <= 8 ? kRates[code] : 0; }

// ------------------------------------------------------------- parser ----

void Parser::reset() {
  len_ = 0;
  overflow_ = false;
  pending_error_ = false;
}

bool Parser::textLine() const { return len_ > 0 && (buf_[0] == 'V' || buf_[0] == 'v' || buf_[0] == 'N'); }

void Parser::reportLine(Event& ev, Malformed why) {
  ev.kind = EventKind::kMalformed;
  ev.why = why;
  ev.text_len = static_cast<uint8_t>(len_);
  for (size_t i = 0; i < len_; ++i) ev.text[i] = buf_[i];
  ev.text[len_] = '\0';
  len_ = 0;
  overflow_ = false;
}

void Parser::finishLine(Event& ev) {
  if (overflow_) {
    reportLine(ev, Malformed::kTooLong);
    return;
  }
  const size_t n = len_;
  const char c0 = n ? buf_[0] : '\0';
  if (n == 0) {
    ev.kind = EventKind::kOk;
  } else if (isFrameStart(c0)) {
    const Malformed m = parseFrameLine(buf_, n, ev.frame, ev.has_timestamp, ev.timestamp_ms);
    if (m != Malformed::kNone) {
      reportLine(ev, m);
      return;
    }
    ev.kind = EventKind::kFrame;
  } else if ((c0 == 'z' || c0 == 'Z') && n == 1) {
    ev.kind = EventKind::kTxAck;
    ev.ack_extended = c0 == 'Z';
  } else if (c0 == 'F' && n == 3) {
    uint32_t v;
    if (!parseHex(buf_ + 1, 2, v)) {
      reportLine(ev, Malformed::kBadHex);
      return;
    }
    ev.kind = EventKind::kStatus;
    ev.status = static_cast<uint8_t>(v);
  } else if (textLine()) {
    ev.kind = EventKind::kText;
    ev.text_len = static_cast<uint8_t>(n);
    for (size_t i = 0; i < n; ++i) ev.text[i] = buf_[i];
    ev.text[n] = '\0';
  } else {
    reportLine(ev, c0 == 'F' ? Malformed::kBadLength : Malformed::kUnknown);
    return;
  }
  len_ = 0;
}

size_t Parser::feed(const uint8_t* data, size_t n, Event& ev) {
  ev.kind = EventKind::kNone;
  if (pending_error_) {
    pending_error_ = false;
    ev.kind = EventKind::kError;
    return 0;
  }
  for (size_t i = 0; i < n; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\r' || c == '\n') {
      if (c == '\n' && !midLine()) continue;  // "\r\n" endings: the '\n' alone is no PDU
      finishLine(ev);
      return i + 1;
    }
    if (c == '\a') {
      if (!midLine()) {
        ev.kind = EventKind::kError;
      } else {
        reportLine(ev, Malformed::kCut);
        pending_error_ = true;
      }
      return i + 1;
    }
    if (isFrameStart(c) && midLine() && !textLine()) {
      reportLine(ev, Malformed::kCut);
      buf_[0] = c;
      len_ = 1;
      return i + 1;
    }
    if (len_ < kMaxLine) buf_[len_++] = c;
    else overflow_ = true;
  }
  return n;
}

}  // namespace omnileap::slcan
