// The three canlog subcommands and their shared arguments.
#pragma once

#include <string>
#include <vector>

#include "tools/canlog/log_input.hpp"

namespace canlog_tool {

struct CommonArgs {
  std::vector<std::string> files;
  InputOptions input;
  std::vector<std::string> maps;   // cat: NEW=OLD
  bool only_mapped = false;
  bool drop_comments = false;
  bool csv = false;                // decode
  std::vector<std::string> buses;  // decode: IF=N
};

int runCat(const CommonArgs& a);
int runDecode(const CommonArgs& a);
int runStats(const CommonArgs& a);

}  // namespace canlog_tool
