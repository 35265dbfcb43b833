// qp-gen: writes random instances of the VMC ground-reaction-force QP
// (tools/qp-gen/vmc_qp_model.hpp) in qp-solve's text format, for the QP
// benchmark and the qp-solve tests. Deterministic for a given --seed,
// --count and --mode.
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>

#include "firmware/runtime/cli.hpp"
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
    "Exit status: 0 written, 1 a file could not be written, 2 usage error.\n";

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

std::FILE* openOut(const omnileap::fwrt::Cli& args, const std::string& path) {
  if (path == "-") return stdout;
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) args.fail("cannot write %s: %s", path.c_str(), std::strerror(errno));
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  const omnileap::fwrt::Cli args("qp-gen", argc, argv);
  long count = 10000;
  unsigned long long seed = 20240601;
  bool traj = false;
  std::string out_path = "-", meta_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") { std::fputs(kUsage, stdout); return 0; }
    if (a == "--count") count = long(args.count(argv[i], args.value(i), 0, 100000000));
    else if (a == "--seed") seed = (unsigned long long)args.count(argv[i], args.value(i), 0, 0x7fffffffffffffffLL);
    else if (a == "--out") out_path = args.value(i);
    else if (a == "--meta") meta_path = args.value(i);
    else if (a == "--mode") {
      const std::string m = args.value(i);
      if (m != "iid" && m != "traj") args.usageError("--mode is iid or traj, not '%s'", m.c_str());
      traj = m == "traj";
    } else args.usageError("unknown argument %s", a.c_str());
  }
  std::FILE* out = openOut(args, out_path);
  std::FILE* meta = meta_path.empty() ? nullptr : openOut(args, meta_path);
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
  bool ok = std::fflush(out) == 0 && !std::ferror(out);
  if (out != stdout) ok = std::fclose(out) == 0 && ok;
  if (meta) ok = std::fclose(meta) == 0 && ok;
  if (!ok) args.fail("write error");
  return 0;
}
