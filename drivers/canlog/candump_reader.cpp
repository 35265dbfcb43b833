#include "drivers/canlog/candump_reader.hpp"

#include <cstring>

namespace omnileap::canlog {

bool CandumpReader::fill() {
  if (eof_) return false;
  const long n = read_(ctx_, chunk_, kChunk);
  if (n < 0) {
    read_failed_ = true;
    eof_ = true;
    return false;
  }
  if (n == 0) {
    eof_ = true;
    return false;
  }
  pos_ = 0;
  end_ = size_t(n);
  return true;
}

CandumpReader::Event CandumpReader::next() {
  size_t len = 0;
  bool too_long = false, any = false, newline = false;
  while (!newline) {
    if (pos_ == end_ && !fill()) break;
    any = true;
    // memchr + memcpy per segment: a byte-by-byte copy into a char buffer
    // makes the compiler reload the members after every store (char aliases all).
    const char* start = chunk_ + pos_;
    const size_t avail = end_ - pos_;
    const char* nl = static_cast<const char*>(std::memchr(start, '\n', avail));
    const size_t seg = nl ? size_t(nl - start) : avail;
    const size_t room = kLineCapacity - len;
    const size_t take = seg < room ? seg : room;
    std::memcpy(line_ + len, start, take);
    len += take;
    if (take < seg) too_long = true;
    pos_ += nl ? seg + 1 : seg;
    newline = nl != nullptr;
  }
  line_len_ = len;
  line_[line_len_] = '\0';
  if (read_failed_ && !newline) return Event::kReadError;
  if (!any || (!newline && line_len_ == 0 && !too_long)) return Event::kEnd;
  ++line_no_;
  if (too_long) {
    err_ = ParseError::kLineTooLong;
    err_col_ = kLineCapacity;
    ++errors_;
    return Event::kError;
  }
  err_col_ = 0;
  err_ = parseCandumpLine(line_, line_len_, rec_, &err_col_);
  if (err_ == ParseError::kOk) {
    ++records_;
    return Event::kRecord;
  }
  if (err_ == ParseError::kComment) {
    ++comments_;
    return Event::kComment;
  }
  ++errors_;
  return Event::kError;
}

}  // namespace omnileap::canlog
