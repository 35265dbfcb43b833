#include "firmware/runtime/cli.hpp"

#include <cerrno>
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
  char* end = nullptr;
  errno = 0;
  const long long n = std::strtoll(v, &end, 10);
  if (!*v || *end || errno || n < lo || n > hi)
    usageError("%s takes a whole number from %lld to %lld, not '%s'", opt, lo, hi, v);
  return n;
}

double Cli::real(const char* opt, const char* v, double lo, double hi) const {
  char* end = nullptr;
  const double x = std::strtod(v, &end);
  // %f: the same text as std::to_string(double) gave in the tools' messages.
  if (!*v || *end || !(x >= lo && x <= hi)) usageError("%s takes a number from %f to %f, not '%s'", opt, lo, hi, v);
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
