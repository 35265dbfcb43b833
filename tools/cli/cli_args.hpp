// Command-line helpers of the host tools (omnileap-robot-emu; the firmware binaries have their own, heap-free, in firmware/runtime/cli.hpp):
// usage errors with the tool's name and exit status 2, whole numbers and
// reals checked against a range, comma-separated lists, and "option needs
// a value". Tools may allocate; header-only so no tool links another's code.
#pragma once

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace omnileap::cli {

class Args {
 public:
  Args(const char* prog, int argc, char** argv) : prog_(prog), argc_(argc), argv_(argv) {}

  // "<prog>: <msg> (try --help)" on stderr, exit 2 (bad usage).
  [[noreturn]] void usageError(const std::string& msg) const {
    std::fprintf(stderr, "%s: %s (try --help)\n", prog_, msg.c_str());
    std::exit(2);
  }
  // "<prog>: <msg>" on stderr, exit 1 (runtime failure).
  [[noreturn]] void fail(const std::string& msg) const {
    std::fprintf(stderr, "%s: %s\n", prog_, msg.c_str());
    std::exit(1);
  }

  // The value after option argv[i] (advances i), or a usage error naming it.
  const char* value(int& i) const {
    if (i + 1 >= argc_) usageError(std::string(argv_[i]) + " needs a value");
    return argv_[++i];
  }

  // A whole number in [lo, hi], or a usage error naming the option and the range.
  long long count(const std::string& opt, const char* v, long long lo, long long hi) const {
    char* end = nullptr;
    errno = 0;
    const long long n = std::strtoll(v, &end, 10);
    if (!*v || *end || errno || n < lo || n > hi)
      usageError(opt + " takes a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", not '" +
                 v + "'");
    return n;
  }

  // A finite number in [lo, hi], or a usage error.
  double real(const std::string& opt, const char* v, double lo, double hi) const {
    char* end = nullptr;
    const double x = std::strtod(v, &end);
    if (!*v || *end || !(x >= lo && x <= hi))
      usageError(opt + " takes a number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", not '" + v +
                 "'");
    return x;
  }

  const char* prog() const { return prog_; }

 private:
  const char* prog_;
  int argc_;
  char** argv_;
};

// "a,b,,c" -> {"a", "b", "", "c"} (empty names kept, for the caller to refuse).
inline std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  size_t p = 0;
  for (;;) {
    const size_t q = s.find(',', p);
    out.push_back(s.substr(p, q == std::string::npos ? std::string::npos : q - p));
    if (q == std::string::npos) break;
    p = q + 1;
  }
  return out;
}

}  // namespace omnileap::cli
