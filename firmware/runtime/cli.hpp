// Command-line helpers of every binary (omnileap-fw, omnileap-fw-sim and
// the host tools): usage errors with the program's name and exit status 2,
// runtime failures with exit status 1, the one strict number parser (whole
// numbers and finite reals checked against a range, the whole string
// consumed), and comma-separated name lists copied into fixed storage. printf-style and heap-free: firmware/ is built without exceptions
// and its libraries may not reference an allocator (tests/scripts/no_heap_symbols.sh).
#pragma once

#include <cstddef>

#include "firmware/io/io_health.hpp"
#include "platform/parse_number.hpp"

namespace omnileap::fwrt {

// The number parser of platform/parse_number.hpp, under the names the
// binaries use.
using platform::NumError;
using platform::parseReal;
using platform::parseWhole;
using platform::realMessage;
using platform::wholeMessage;
using platform::kNumMessageCap;

class Cli {
 public:
  Cli(const char* prog, int argc, char** argv) : prog_(prog), argc_(argc), argv_(argv) {}

  // "<prog>: <msg> (try --help)" on stderr, exit 2 (bad usage).
  [[noreturn]] void usageError(const char* fmt, ...) const __attribute__((format(printf, 2, 3)));
  // "<prog>: <msg>" on stderr, exit 1 (runtime failure).
  [[noreturn]] void fail(const char* fmt, ...) const __attribute__((format(printf, 2, 3)));

  // The value after option argv[i] (advances i), or a usage error naming it.
  const char* value(int& i) const;
  // A whole number in [lo, hi] (parseWhole), or a usage error naming the
  // option, the value and the range.
  long long count(const char* opt, const char* v, long long lo, long long hi) const;
  // A finite number in [lo, hi] (parseReal), or a usage error.
  double real(const char* opt, const char* v, double lo, double hi) const;

  const char* prog() const { return prog_; }
  int argc() const { return argc_; }
  const char* arg(int i) const { return argv_[i]; }

 private:
  const char* prog_;
  int argc_;
  char** argv_;
};

// "a,b,,c" -> {"a", "b", "", "c"}: empty names are kept for the caller to
// refuse; names beyond kMax are counted in `size` but not stored.
struct NameList {
  static constexpr int kMax = fw::kIoBuses;  // 4 actuator buses + the IMU bus
  static constexpr size_t kNameCap = 64;    // as drivers/slcan keeps a device path, with its '\0'
  char names[kMax][kNameCap] = {};
  int size = 0;
  bool too_long = false;  // some stored name was cut at kNameCap - 1 characters
  bool empty() const { return size == 0; }
};
void splitList(const char* s, NameList& out);

}  // namespace omnileap::fwrt
