// qp-solve: solves QPs written one per line (see --help) with the project's
// fixed-size solver (control/qp) and prints "status objective x1 ... xn".
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

#include <sys/stat.h>

#include <cerrno>

#include "control/qp/dense_qp_sizes.hpp"
#include "firmware/runtime/cli.hpp"
#include "platform/output_file.hpp"
#include "tools/qp-solve/qp_text.hpp"

using namespace omnileap::qp;

namespace {

const char* kUsage =
    "usage: qp-solve [--max-iter K] [--warm] [FILE ...]\n"
    "Solves  min 1/2 x'Hx + g'x  s.t.  lb <= A x <= ub  for every problem line of the\n"
    "FILEs (or of standard input when none is given, or for the FILE '-').\n"
    "A problem line is, whitespace separated:\n"
    "  n m  H (n*n, row major)  g (n)  A (m*n, row major)  lb (m)  ub (m)\n"
    "with 'inf' / '-inf' for a missing bound and lb == ub for an equality.\n"
    "Blank lines and lines starting with '#' are skipped.\n"
    "Output, one line per problem:  status objective x1 ... xn  (%.17g), where status is\n"
    "optimal, infeasible, iteration_limit or bad_input (x = 0 unless optimal or\n"
    "iteration_limit); a line that cannot be parsed prints 'parse_error' and a message\n"
    "with its line number on stderr.\n"
    "Sizes: n <= 24 and m <= 48 (fixed-capacity solvers; smaller problems are padded\n"
    "with decoupled dummy variables and free rows, which change nothing).\n"
    "  --max-iter K   active-set changes allowed per problem (default 3*(n+m) of the\n"
    "                 capacity used)\n"
    "  --warm         warm-start each problem from the previous answer of the same\n"
    "                 capacity (for consecutive, similar problems, e.g. control ticks);\n"
    "                 the answers are those of cold solves\n"
    "Numbers are checked whole: --max-iter 0..100000000; n and m of a line are\n"
    "checked against the sizes above before anything is read into memory.\n"
    "Exit status: 0 all lines parsed, 1 some line was malformed, 2 usage or file error\n"
    "(a FILE that cannot be read, a directory, standard output that cannot be written).\n";

int g_max_iter = -1;
bool g_warm = false;

template <int N, int M>
void solveFixed(const qptext::DenseQp& q) {
  static DenseQpSolver<N, M> solver;  // large objects: keep them off the stack
  static QpProblem<N, M> p;
  static QpSolution<N, M> s;
  if (g_max_iter >= 0) solver.setMaxIterations(g_max_iter);
  qptext::toFixed(q, p);
  if (g_warm) solver.solve(p, s, s);  // s still holds the previous answer: the guess
  else solver.solve(p, s);
  std::printf("%s %.17g", toString(s.status), s.objective);
  for (int i = 0; i < q.n; ++i) std::printf(" %.17g", s.x(i));
  std::printf("\n");
}

// Smallest capacity that holds the problem; false when none does.
bool dispatch(const qptext::DenseQp& q) {
  if (q.n <= 4 && q.m <= 8) solveFixed<4, 8>(q);
  else if (q.n <= 12 && q.m <= 20) solveFixed<12, 20>(q);
  else if (q.n <= 12 && q.m <= 32) solveFixed<12, 32>(q);
  else if (q.n <= 18 && q.m <= 30) solveFixed<18, 30>(q);
  else if (q.n <= 24 && q.m <= 48) solveFixed<24, 48>(q);
  else return false;
  return true;
}

bool processStream(std::istream& in, const std::string& name) {
  bool ok = true;
  std::string line, err;
  qptext::DenseQp q;
  size_t ln = 0;
  while (std::getline(in, line)) {
    ++ln;
    if (qptext::isSkippable(line)) continue;
    if (!qptext::parseLine(line, q, err)) {
      std::fprintf(stderr, "qp-solve: %s:%zu: %s\n", name.c_str(), ln, err.c_str());
      std::printf("parse_error\n");
      ok = false;
      continue;
    }
    if (!dispatch(q)) {  // (parseLine already refuses sizes beyond the largest capacity)
      std::fprintf(stderr, "qp-solve: %s:%zu: size n=%d m=%d not supported (n <= 24, m <= 48)\n", name.c_str(), ln,
                   q.n, q.m);
      std::printf("parse_error\n");
      ok = false;
    }
  }
  std::fflush(stdout);
  return ok;
}

constexpr long long kMaxIter = 100000000;

int run(int argc, char** argv) {
  const omnileap::fwrt::Cli cli("qp-solve", argc, argv);
  bool ok = true;
  int files = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") { std::fputs(kUsage, stdout); return 0; }
    if (a == "--warm") { g_warm = true; continue; }
    if (a == "--max-iter") {
      g_max_iter = int(cli.count("--max-iter", cli.value(i), 0, kMaxIter));
      continue;
    }
    if (a.size() > 1 && a[0] == '-') { std::fprintf(stderr, "qp-solve: unknown option %s (try --help)\n", a.c_str()); return 2; }
  }
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--max-iter") { ++i; continue; }
    if (a == "--warm") continue;
    ++files;
    if (a == "-") { ok = processStream(std::cin, "<stdin>") && ok; continue; }
    struct stat st;
    if (::stat(a.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
      std::fprintf(stderr, "qp-solve: cannot read %s: %s\n", a.c_str(), std::strerror(EISDIR));
      return 2;
    }
    std::ifstream f(a);
    if (!f) { std::fprintf(stderr, "qp-solve: cannot open %s: %s\n", a.c_str(), std::strerror(errno)); return 2; }
    ok = processStream(f, a) && ok;
    if (f.bad()) { std::fprintf(stderr, "qp-solve: cannot read %s: %s\n", a.c_str(), std::strerror(errno)); return 2; }
  }
  if (files == 0) ok = processStream(std::cin, "<stdin>");
  return ok ? 0 : 1;
}

}  // namespace

// Standard output checked at the end: a result that could not be written is
// exit 2 with the OS error, never 0.
int main(int argc, char** argv) {
  omnileap::platform::captureStdoutErrors("qp-solve");
  return omnileap::platform::finishStdout("qp-solve", run(argc, argv), 2);
}
