#include "code_profile.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace omnileap::fwsim {

const CodeProfileRow* CodeProfile::find(const std::string& name) const {
  for (const CodeProfileRow& r : rows)
    if (r.name == name) return &r;
  return nullptr;
}

bool readCodeProfile(const std::string& path, CodeProfile& out, std::string& err) {
  out = CodeProfile{};
  out.path = path;
  FILE* f = std::fopen(path.c_str(), "r");
  if (!f) {
    err = path + ": " + std::strerror(errno);
    return false;
  }
  char line[512];
  int n = 0;
  bool ok = true;
  while (std::fgets(line, sizeof line, f)) {
    ++n;
    const char* p = line;
    while (*p == ' ' || *p == '\t') ++p;
    if (*p == '#' || *p == '\n' || *p == '\0') continue;
    CodeProfileRow r;
    char name[128];
    unsigned long long runs = 0;
    long long mx = 0;
    double mean = 0;
    if (std::sscanf(p, "stage %127s runs %llu max %lld mean %lf", name, &runs, &mx, &mean) == 4) {
      r.name = name;
    } else if (std::sscanf(p, "tick runs %llu max %lld mean %lf", &runs, &mx, &mean) == 3) {
      r.name = "tick";
    } else {
      err = path + ":" + std::to_string(n) +
            ": expected 'stage NAME runs N max M mean X' or 'tick runs N max M mean X'";
      ok = false;
      break;
    }
    if (runs == 0 || mx <= 0 || !(mean > 0.0) || mean > double(mx)) {
      err = path + ":" + std::to_string(n) + ": runs >= 1 and 0 < mean <= max are needed";
      ok = false;
      break;
    }
    r.runs = runs;
    r.max_instructions = mx;
    r.mean_instructions = mean;
    out.rows.push_back(r);
  }
  std::fclose(f);
  if (ok && !out.find("tick")) {
    err = path + ": no 'tick' line";
    ok = false;
  }
  return ok;
}

}  // namespace omnileap::fwsim
