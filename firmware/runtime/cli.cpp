#include "firmware/runtime/cli.hpp"

#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace omnileap::fwrt {

namespace {
// "<prog>: <formatted message><tail>" on stderr, then exit with `status`.
[[noreturn]] void reportAndExit(const char* prog, int status, const char* tail, const char* fmt, va_list ap) {
  std::fprintf(stderr, "%s: ", prog);
  std::vfprintf(stderr, fmt, ap);
  std::fprintf(stderr, "%s\n", tail);
  std::exit(status);
}
}  // namespace

void Cli::usageError(const char* fmt, ...) const {
  va_list ap;
  va_start(ap, fmt);
  reportAndExit(prog_, 2, " (try --help)", fmt, ap);
}

void Cli::fail(const char* fmt, ...) const {
  va_list ap;
  va_start(ap, fmt);
  reportAndExit(prog_, 1, "", fmt, ap);
}

const char* Cli::value(int& i) const {
  if (i + 1 >= argc_) usageError("%s needs a value", argv_[i]);
  return argv_[++i];
}

long long Cli::count(const char* opt, const char* v, long long lo, long long hi) const {
  long long n = 0;
  const NumError e = parseWhole(v, lo, hi, n);
  if (e != NumError::kOk) {
    char m[kNumMessageCap];
    usageError("%s", wholeMessage(m, sizeof m, opt, v, lo, hi, e));
  }
  return n;
}

double Cli::real(const char* opt, const char* v, double lo, double hi) const {
  double x = 0.0;
  const NumError e = parseReal(v, lo, hi, x);
  if (e != NumError::kOk) {
    char m[kNumMessageCap];
    usageError("%s", realMessage(m, sizeof m, opt, v, lo, hi, e));
  }
  return x;
}

void splitList(const char* s, NameList& out) {
  out = NameList{};
  for (;;) {
    const char* comma = std::strchr(s, ',');
    const size_t n = comma ? size_t(comma - s) : std::strlen(s);
    if (out.size < NameList::kMax) {
      const size_t keep = n < NameList::kNameCap - 1 ? n : NameList::kNameCap - 1;
      if (keep < n) out.too_long = true;
      std::memcpy(out.names[out.size], s, keep);
      out.names[out.size][keep] = '\0';
    }
    ++out.size;
    if (!comma) break;
    s = comma + 1;
  }
}

}  // namespace omnileap::fwrt
