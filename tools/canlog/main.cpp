// canlog: read, check, decode and summarise can-utils log files
// (candump -l format). See drivers/canlog/README.md.
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "platform/output_file.hpp"
#include "tools/canlog/subcommands.hpp"

namespace {

void usage(FILE* out) {
  std::fprintf(out,
               "usage: canlog <command> [options] FILE...   (FILE '-' = stdin)\n"
               "\n"
               "commands:\n"
               "  cat FILE...      print every frame in canonical candump log format (upper-case\n"
               "                   hex; byte-identical to candump -l output); comment lines are\n"
               "                   copied unless --drop-comments\n"
               "      --map NEW=OLD       rename interface OLD to NEW (like canplayer vcan0=can0;\n"
               "                          up to 20)\n"
               "      --only-mapped       with --map: drop frames of interfaces not named\n"
               "      --drop-comments     do not copy comment lines\n"
               "  decode FILE...   table of Mini Cheetah actuator commands/replies (joint space:\n"
               "                   bus, joint, q, qd, kp, kd, tau) and IMU frames\n"
               "      --csv               comma-separated output with a header line\n"
               "      --bus IF=N          interface IF is bus N (default: the config's\n"
               "                          can0..can3, omnileap-fw's log names sim0..sim3\n"
               "                          (--sim) and slcan0..slcan3 (--slcan), and\n"
               "                          vcan0..vcan3 = buses 0..3; IMU frames are found by ID)\n"
               "  stats FILE...    per interface and per ID: frames, rate, inter-frame gap\n"
               "                   min/median/max\n"
               "\n"
               "common options:\n"
               "  --stop-on-error   stop at the first malformed line (default: report it as\n"
               "                    FILE:LINE:COL: error: ... on stderr and go on)\n"
               "  -h, --help        this text\n"
               "\n"
               "A file with a non-text byte (a binary file) is refused at that line; a file\n"
               "with no frame line is an error; timestamps that go back are warned about.\n"
               "\n"
               "exit status: 0 ok, 1 malformed input (malformed lines, a non-text byte, no\n"
               "frame line), 2 usage or I/O error (a file that cannot be read, standard\n"
               "output that cannot be written)\n");
}

int run(int argc, char** argv) {
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  const std::string cmd = argv[1];
  if (cmd == "-h" || cmd == "--help" || cmd == "help") {
    usage(stdout);
    return 0;
  }
  canlog_tool::CommonArgs args;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* opt) -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "canlog: %s needs a value (try --help)\n", opt);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      usage(stdout);
      return 0;
    } else if (a == "--stop-on-error") {
      args.input.stop_on_error = true;
    } else if (a == "--map") {
      args.maps.push_back(value("--map"));
    } else if (a == "--only-mapped") {
      args.only_mapped = true;
    } else if (a == "--drop-comments") {
      args.drop_comments = true;
    } else if (a == "--csv") {
      args.csv = true;
    } else if (a == "--bus") {
      args.buses.push_back(value("--bus"));
    } else if (a.size() > 1 && a[0] == '-') {
      std::fprintf(stderr, "canlog: unknown option %s (try --help)\n", a.c_str());
      return 2;
    } else {
      args.files.push_back(a);
    }
  }
  if (args.files.empty()) {
    std::fprintf(stderr, "canlog %s: no input file (use - for stdin; try --help)\n", cmd.c_str());
    return 2;
  }
  if (cmd == "cat") return canlog_tool::runCat(args);
  if (cmd == "decode") return canlog_tool::runDecode(args);
  if (cmd == "stats") return canlog_tool::runStats(args);
  std::fprintf(stderr, "canlog: unknown command '%s' (try --help)\n", cmd.c_str());
  return 2;
}

}  // namespace

// Standard output is checked at the end: output that could not be written
// (a full disk, /dev/full, a closed pipe) is exit 2 with the OS error.
int main(int argc, char** argv) {
  omnileap::platform::captureStdoutErrors("canlog");
  return omnileap::platform::finishStdout("canlog", run(argc, argv), 2);
}
