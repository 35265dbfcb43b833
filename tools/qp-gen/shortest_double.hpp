// A double as the shortest text that reads back as the same double, spelled
// the way Python's repr() spells it ("0.5", "250.0", "-1.8e-05", "inf"), so
// that qp-gen's files are byte-identical to the Python generator's: fixed
// notation when the decimal exponent e is in [-5, 15], with ".0" added to a
// whole number; otherwise d.ddde+XX with at least two exponent digits.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>

namespace omnileap::qpgen {

inline std::string shortestDouble(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  // Shortest round-trip digits in scientific form: [-]d[.ddd]e(+|-)XX.
  const auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific);
  const std::string sci(buf, res.ptr);
  const size_t epos = sci.find('e');
  const int e = std::atoi(sci.c_str() + epos + 1);
  const bool neg = sci[0] == '-';
  std::string digits;
  for (size_t i = neg ? 1 : 0; i < epos; ++i)
    if (sci[i] != '.') digits += sci[i];
  std::string out = neg ? "-" : "";
  if (e < -4 || e >= 16) {
    out += digits.substr(0, 1);
    if (digits.size() > 1) out += "." + digits.substr(1);
    out += e < 0 ? "e-" : "e+";
    const int ae = e < 0 ? -e : e;
    if (ae < 10) out += "0";
    return out + std::to_string(ae);
  }
  const int point = e + 1;  // digits before the decimal point
  if (point <= 0) return out + "0." + std::string(size_t(-point), '0') + digits;
  if (size_t(point) >= digits.size()) return out + digits + std::string(size_t(point) - digits.size(), '0') + ".0";
  return out + digits.substr(0, size_t(point)) + "." + digits.substr(size_t(point));
}

}  // namespace omnileap::qpgen
