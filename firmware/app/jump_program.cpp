#include "firmware/app/jump_program.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace omnileap::fw {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// Reads a finite number at p; advances p past it.
bool number(const char*& p, double& v) {
  char* end = nullptr;
  v = std::strtod(p, &end);
  if (end == p || !std::isfinite(v)) return false;
  p = end;
  return true;
}

}  // namespace

bool parseJumpProgram(const char* text, JumpProgram& out, char* err, size_t err_cap) {
  out.size = 0;
  if (!text || !*text) {
    std::snprintf(err, err_cap, "empty jump program (expected direction_deg:distance_m[:yaw_deg],...)");
    return false;
  }
  const char* p = text;
  int item = 1;
  for (;;) {
    if (out.size >= kMaxProgram) {
      std::snprintf(err, err_cap, "jump program longer than %d jumps", kMaxProgram);
      return false;
    }
    double dir = 0, dist = 0, yaw = 0;
    const char* start = p;
    bool ok = number(p, dir) && *p == ':';
    if (ok) {
      ++p;
      ok = number(p, dist);
    }
    if (ok && *p == ':') {
      ++p;
      ok = number(p, yaw);
    }
    if (ok && *p != ',' && *p != '\0') ok = false;
    if (ok && dist < 0.0) {
      std::snprintf(err, err_cap, "jump %d (\"%.*s\"): distance must be >= 0", item, int(p - start), start);
      return false;
    }
    if (!ok) {
      int n = 0;
      while (start[n] && start[n] != ',') ++n;
      std::snprintf(err, err_cap, "jump %d (\"%.*s\"): expected direction_deg:distance_m[:yaw_deg]", item, n, start);
      return false;
    }
    jump::JumpCommand& c = out.cmd[out.size++];
    c.direction_rad = dir * kDegToRad;
    c.distance_m = dist;
    c.yaw_rad = yaw * kDegToRad;
    if (*p == '\0') break;
    ++p;
    ++item;
  }
  return true;
}

}  // namespace omnileap::fw
