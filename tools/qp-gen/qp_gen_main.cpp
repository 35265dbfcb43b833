// qp-gen: writes random instances of the VMC ground-reaction-force QP
// (tools/qp-gen/vmc_qp_model.hpp) in qp-solve's text format, for the QP
// benchmark and the qp-solve tests. Deterministic for a given --seed,
// --count and --mode.
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>

#include "firmware/runtime/cli.hpp"
#include "platform/output_file.hpp"
#include "tools/qp-gen/shortest_double.hpp"
#include "tools/qp-gen/vmc_qp_draw.hpp"

using namespace omnileap::qpgen;

namespace {

const char* kUsage =
    "usage: qp-gen [--count N] [--seed S] [--mode iid|traj] [--out FILE] [--meta FILE]\n"
    "Writes random instances of the quadruped's VMC ground-reaction-force QP\n"
    "(n = 12 foot forces, m = 20 friction-pyramid and normal-force rows), one per line:\n"
    "  n m  H (row major)  g  A (row major)  lb  ub\n"
    "the format qp-solve reads ('inf' / '-inf' for a missing bound); every number is\n"
    "the shortest text that reads back as the same double.\n"
    "  --count N       instances (default 10000)\n"
    "  --seed S        seed, 0 .. 2^63-1 (default 20240601); the random stream is\n"
    "                  that of Python's random.Random(S)\n"
    "  --mode iid      independent instances (default)\n"
    "  --mode traj     a smooth trajectory sampled at 1 kHz: consecutive instances are\n"
    "                  close, as consecutive control ticks are (for warm starts)\n"
    "  --out FILE      output file (default standard output, also for '-')\n"
    "  --meta FILE     also write each instance's raw parameters, one line each:\n"
    "                  idx, 4 feet x (x y z) relative to the CoM [m], a_ref [m/s^2],\n"
    "                  wdot_ref [rad/s^2], and c = N'QN, the constant the QP leaves\n"
    "                  out (objective + c is the tracking cost, >= 0)\n"
    "Files are written under a temporary name and renamed into place when complete.\n"
    "Exit status: 0 written, 1 a file (or standard output) could not be written,\n"
    "2 usage error.\n";

void put(std::FILE* f, double v, bool first = false) {
  if (!first) std::fputc(' ', f);
  std::fputs(shortestDouble(v).c_str(), f);
}

void writeInstance(std::FILE* f, const VmcQp& q) {
  std::fprintf(f, "%d %d", kVars, kRows);
  for (int r = 0; r < kVars; ++r)
    for (int c = 0; c < kVars; ++c) put(f, q.p.H(r, c));
  for (int r = 0; r < kVars; ++r) put(f, q.p.g(r));
  for (int r = 0; r < kRows; ++r)
    for (int c = 0; c < kVars; ++c) put(f, q.p.A(r, c));
  for (int r = 0; r < kRows; ++r) put(f, q.p.lb(r));
  for (int r = 0; r < kRows; ++r) put(f, q.p.ub(r));
  std::fputc('\n', f);
}

void writeMeta(std::FILE* f, long idx, const VmcParams& v, double c) {
  std::fprintf(f, "%ld", idx);
  for (const auto& foot : v.foot)
    for (double x : foot) put(f, x);
  for (double x : v.a_ref) put(f, x);
  for (double x : v.wdot_ref) put(f, x);
  put(f, c);
  std::fputc('\n', f);
}

// Opened before anything is drawn; renamed into place only when complete.
void openOut(const omnileap::fwrt::Cli& args, omnileap::platform::OutputFile& out, const std::string& path) {
  if (!out.open(path.c_str())) args.fail("%s", out.message());
}

}  // namespace

int main(int argc, char** argv) {
  omnileap::platform::captureStdoutErrors("qp-gen");
  const omnileap::fwrt::Cli args("qp-gen", argc, argv);
  long count = 10000;
  unsigned long long seed = 20240601;
  bool traj = false;
  std::string out_path = "-", meta_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") { std::fputs(kUsage, stdout); return 0; }
    if (a == "--count") count = long(args.count("--count", args.value(i), 0, 100000000));
    else if (a == "--seed") seed = (unsigned long long)args.count("--seed", args.value(i), 0, 0x7fffffffffffffffLL);
    else if (a == "--out") out_path = args.value(i);
    else if (a == "--meta") meta_path = args.value(i);
    else if (a == "--mode") {
      const std::string m = args.value(i);
      if (m != "iid" && m != "traj") args.usageError("--mode is iid or traj, not '%s'", m.c_str());
      traj = m == "traj";
    } else args.usageError("unknown argument %s", a.c_str());
  }
  omnileap::platform::OutputFile out_file, meta_file;
  openOut(args, out_file, out_path);
  if (!meta_path.empty()) openOut(args, meta_file, meta_path);
  std::FILE* out = out_file.stream();
  std::FILE* meta = meta_file.stream();
  if (meta) std::fputs("# idx r1x r1y r1z ... r4z ax ay az wdx wdy wdz c\n", meta);
  PyRandom rng(seed);
  // traj draws its oscillators once from the stream; iid draws every instance.
  std::optional<VmcTrajectory> path;
  if (traj) path.emplace(rng);
  for (long k = 0; k < count; ++k) {
    const VmcParams v = path ? path->at(k) : drawIid(rng);
    const VmcQp q = buildVmcQp(v);
    writeInstance(out, q);
    if (meta) writeMeta(meta, k, v, q.c);
  }
  if (meta && !meta_file.commit()) args.fail("%s", meta_file.message());
  if (!out_file.commit()) args.fail("%s", out_file.message());
  return 0;
}
