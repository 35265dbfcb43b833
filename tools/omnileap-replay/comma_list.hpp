// The comma-separated lists of omnileap-replay's options and header lines
// (--can a,b,..., --map vcan0=0,..., --tol q_ref=0.01,..., --bus 0,2):
// "a,,b" gives an empty middle item and "" one empty item, so each caller's
// own item check names the bad item.
#pragma once

#include <string>
#include <vector>

namespace replay {

inline std::vector<std::string> splitCommaList(const std::string& s) {
  std::vector<std::string> out;
  size_t pos = 0;
  for (;;) {
    const size_t c = s.find(',', pos);
    out.push_back(s.substr(pos, c == std::string::npos ? std::string::npos : c - pos));
    if (c == std::string::npos) return out;
    pos = c + 1;
  }
}

}  // namespace replay
