#include "drivers/canlog/candump_reader.hpp"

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
  line_len_ = 0;
  bool too_long = false, any = false, newline = false;
  while (!newline) {
    if (pos_ == end_ && !fill()) break;
    any = true;
    while (pos_ < end_) {
      const char c = chunk_[pos_++];
      if (c == '\n') {
        newline = true;
        break;
      }
      if (line_len_ < kLineCapacity) line_[line_len_++] = c;
      else too_long = true;
    }
  }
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
