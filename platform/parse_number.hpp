// The one strict number parser of every binary (the robot binary's
// options and jump program, the host tools' options, numbers and sizes read
// from files). A value is accepted only when the whole string is the number:
// no empty string, no leading blank, nothing after it, within [lo, hi].
// Whole numbers are base 10 ("1e3", "1.5", "0x10" are not whole numbers);
// reals are finite (no "nan", "inf", nor a number that overflows). The
// messages give the reason and the range first, then the value (a long
// value is shortened with "...", never the reason). Heap-free, no exceptions.
#pragma once

#include <cstddef>

namespace omnileap::platform {

enum class NumError { kOk, kEmpty, kNotANumber, kOutOfRange };
NumError parseWhole(const char* s, long long lo, long long hi, long long& out);
NumError parseReal(const char* s, double lo, double hi, double& out);

// "<what> takes a whole number from <lo> to <hi>, not '<s>'" (or "a number",
// "is empty"): the reason and the range first, then the value (a long value
// is shortened with "...", never the reason). Returns `buf`.
inline constexpr size_t kNumMessageCap = 256;
const char* wholeMessage(char* buf, size_t cap, const char* what, const char* s, long long lo, long long hi,
                         NumError e);
const char* realMessage(char* buf, size_t cap, const char* what, const char* s, double lo, double hi, NumError e);

}  // namespace omnileap::platform
