#include "firmware/app/jump_program.hpp"

#include <cfloat>
#include <cstdio>
#include <cstring>

#include "platform/parse_number.hpp"

namespace omnileap::fw {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr size_t kFieldCap = 48;  // longer than any number worth typing

// The field [p, end) as a finite number (platform/parse_number: the whole
// field, nothing else); the range checks are validateJumpCommand's.
bool field(const char* p, const char* end, double& v) {
  const size_t n = size_t(end - p);
  if (n == 0 || n >= kFieldCap) return false;
  char buf[kFieldCap];
  std::memcpy(buf, p, n);
  buf[n] = '\0';
  return platform::parseReal(buf, -DBL_MAX, DBL_MAX, v) == platform::NumError::kOk;
}

}  // namespace

bool parseJumpProgram(const char* text, JumpProgram& out, char* err, size_t err_cap) {
  out.size = 0;
  if (!text || !*text) {
    std::snprintf(err, err_cap, "empty jump program (expected direction_deg:distance_m[:yaw_deg],...)");
    return false;
  }
  const char* p = text;
  for (int item = 1;; ++item) {
    const char* comma = std::strchr(p, ',');
    const char* end = comma ? comma : p + std::strlen(p);
    const int len = int(end - p);
    if (out.size >= kMaxProgram) {
      std::snprintf(err, err_cap, "jump program longer than %d jumps", kMaxProgram);
      return false;
    }
    // Two or three fields separated by ':'.
    const char* c1 = static_cast<const char*>(std::memchr(p, ':', size_t(len)));
    const char* c2 = c1 ? static_cast<const char*>(std::memchr(c1 + 1, ':', size_t(end - c1 - 1))) : nullptr;
    const char* c3 = c2 ? static_cast<const char*>(std::memchr(c2 + 1, ':', size_t(end - c2 - 1))) : nullptr;
    double dir = 0, dist = 0, yaw = 0;
    const bool ok = c1 && !c3 && field(p, c1, dir) && field(c1 + 1, c2 ? c2 : end, dist) &&
                    (!c2 || field(c2 + 1, end, yaw));
    if (!ok) {
      std::snprintf(err, err_cap, "jump %d (\"%.*s%s\"): expected direction_deg:distance_m[:yaw_deg], finite numbers",
                    item, len < 40 ? len : 40, p, len > 40 ? "..." : "");
      return false;
    }
    jump::JumpCommand& c = out.cmd[out.size];
    c.direction_rad = dir * kDegToRad;
    c.distance_m = dist;
    c.yaw_rad = yaw * kDegToRad;
    char why[jump::kJumpCheckCap];
    if (!jump::validateJumpCommand(c, why, sizeof why)) {
      std::snprintf(err, err_cap, "jump %d (\"%.*s%s\"): %s", item, len < 40 ? len : 40, p, len > 40 ? "..." : "", why);
      return false;
    }
    ++out.size;
    if (!comma) break;
    p = comma + 1;
  }
  return true;
}

}  // namespace omnileap::fw
