#include "platform/parse_number.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace omnileap::platform {

namespace {
bool startsWithBlank(const char* s) { return *s == ' ' || (*s >= '\t' && *s <= '\r'); }

// The value as quoted in a message: at most 40 characters, then "...".
constexpr int kShownValue = 40;
const char* ellipsis(const char* s) { return std::strlen(s) > size_t(kShownValue) ? "..." : ""; }
}  // namespace

NumError parseWhole(const char* s, long long lo, long long hi, long long& out) {
  if (!s || !*s) return NumError::kEmpty;
  if (startsWithBlank(s)) return NumError::kNotANumber;
  char* end = nullptr;
  errno = 0;
  const long long n = std::strtoll(s, &end, 10);
  if (end == s || *end) return NumError::kNotANumber;
  if (errno == ERANGE || n < lo || n > hi) return NumError::kOutOfRange;
  out = n;
  return NumError::kOk;
}

NumError parseReal(const char* s, double lo, double hi, double& out) {
  if (!s || !*s) return NumError::kEmpty;
  if (startsWithBlank(s)) return NumError::kNotANumber;
  char* end = nullptr;
  const double x = std::strtod(s, &end);
  if (end == s || *end) return NumError::kNotANumber;
  if (!std::isfinite(x) || !(x >= lo && x <= hi)) return NumError::kOutOfRange;
  out = x;
  return NumError::kOk;
}

const char* wholeMessage(char* buf, size_t cap, const char* what, const char* s, long long lo, long long hi,
                         NumError e) {
  if (e == NumError::kEmpty)
    std::snprintf(buf, cap, "%s is empty: it takes a whole number from %lld to %lld", what, lo, hi);
  else
    std::snprintf(buf, cap, "%s takes a whole number from %lld to %lld, not '%.*s%s'", what, lo, hi, kShownValue, s,
                  ellipsis(s));
  return buf;
}

const char* realMessage(char* buf, size_t cap, const char* what, const char* s, double lo, double hi, NumError e) {
  // %.10g: a bound like 1e308 is 5 characters, not 300 digits.
  if (e == NumError::kEmpty)
    std::snprintf(buf, cap, "%s is empty: it takes a number from %.10g to %.10g", what, lo, hi);
  else
    std::snprintf(buf, cap, "%s takes a finite number from %.10g to %.10g, not '%.*s%s'", what, lo, hi, kShownValue, s,
                  ellipsis(s));
  return buf;
}

}  // namespace omnileap::platform
