#include "plots.hpp"

#include <cstdio>
#include <cstdlib>

#include "platform/output_file.hpp"
#include "tick_log.hpp"

namespace omnileap::simtool {

namespace {
std::string col(const std::string& n) { return std::to_string(CsvTickLog::columnOf(n)); }
}  // namespace

bool plotRun(const std::string& csv, const std::string& dir, const hil::JumpResult& j, double landing_start,
             std::string& written, bool& missing) {
  missing = false;
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    missing = true;
    std::fprintf(stderr, "omnileap-sim: gnuplot not found (apt-get install gnuplot-nox): no plots\n");
    return false;
  }
  const std::string script = dir + "/plots.gp";
  platform::OutputFile out;
  if (!out.open(script.c_str())) {
    std::fprintf(stderr, "omnileap-sim: %s\n", out.message());
    return false;
  }
  FILE* f = out.stream();
  const auto& lim = config::kRobot.limits.tau_max;
  const double t0 = j.t_command - 0.05, t1 = j.t_end;
  // noenhanced: "tau_ff" is a name, not tau with a subscript f.
  std::fprintf(f, "set datafile separator ','\nset key outside right\nset grid\nset termoption noenhanced\n");
  std::fprintf(f, "set terminal pngcairo size 1100,800 font ',10' noenhanced\n");
  // Torques of the rear-right leg.
  std::fprintf(f, "set output '%s/torque_rr.png'\nset multiplot layout 3,1 title 'Rear-right leg joint torque, first jump'\n",
               dir.c_str());
  std::fprintf(f, "set xlabel 'time [s]'\n");
  const char* jn[3] = {"abad", "hip", "knee"};
  const double marks[3] = {j.t_push, j.t_liftoff, landing_start};
  const char* colors[3] = {"blue", "dark-red", "dark-green"};
  const char* mark_names[3] = {"push starts", "lift-off", "landing phase"};
  for (int k = 0; k < 3; ++k) {
    std::fprintf(f, "unset arrow\nset xrange [%g:%g]\nset yrange [%g:%g]\n", t0, t1, -1.25 * lim[k], 1.25 * lim[k]);
    for (int m = 0; m < 3; ++m)
      if (marks[m] > 0)
        std::fprintf(f, "set arrow from %g, graph 0 to %g, graph 1 nohead lc rgb '%s' lw 2\n", marks[m], marks[m],
                     colors[m]);
    std::fprintf(f, "set ylabel 'RR %s [N m]'\n", jn[k]);
    std::fprintf(f,
                 "plot '%s' every ::1 using 1:%s with lines lw 2 title 'tau (applied)', '' every ::1 using 1:%s with lines "
                 "dt 2 title 'tau_ff (feed-forward)', %g with lines lc rgb 'red' dt 3 title '+limit', %g with lines lc "
                 "rgb 'red' dt 3 title '-limit'",
                 csv.c_str(), col(std::string("tau_RR_") + jn[k]).c_str(), col(std::string("tau_ff_RR_") + jn[k]).c_str(),
                 lim[k], -lim[k]);
    // The phase marks are arrows, which have no key entry: empty plots give them one.
    for (int m = 0; m < 3; ++m)
      if (marks[m] > 0) std::fprintf(f, ", NaN with lines lc rgb '%s' lw 2 title '%s'", colors[m], mark_names[m]);
    std::fprintf(f, "\n");
  }
  std::fprintf(f, "unset multiplot\nunset arrow\n");
  // CoM path, top and side, all jumps of the run. The reference is the
  // controller's CoM target: the standing pose, the planner's push-off
  // trajectory and the landing target. In flight no CoM reference is tracked
  // (the flight PD holds joint angles; the logged value is frozen at
  // lift-off), so it is left out there; a jump (> 2 cm in one 1 ms sample:
  // touch-down, or the reset to the start between jumps) breaks the line
  // instead of drawing a straight segment across it.
  std::fprintf(f, "gap(x, y, lx, ly) = abs(x - lx) + abs(y - ly) > 0.02\n");
  std::fprintf(f, "ax(x, y) = (b = gap(x, y, alx, aly), alx = x, aly = y, b ? NaN : x)\n");
  std::fprintf(f, "rx(x, y, ph) = (b = gap(x, y, rlx, rly), rlx = x, rly = y, (b || ph == %d) ? NaN : x)\n",
               int(jump::Phase::kFlight));
  std::fprintf(f, "set output '%s/com_path.png'\nset multiplot layout 1,2 title 'CoM path of every jump: actual (model "
                  "truth) vs the controller reference (black, a dot every 0.1 s; none in flight)'\n",
               dir.c_str());
  std::fprintf(f, "set autoscale\nset size ratio -1\nset xlabel 'x [m]'\nset ylabel 'y [m]'\nset title 'top view'\n");
  for (int view = 0; view < 2; ++view) {
    const char* y = view == 0 ? "y" : "z";
    if (view == 1) std::fprintf(f, "set size noratio\nset ylabel 'z [m]'\nset title 'side view'\n");
    std::fprintf(f,
                 "alx = NaN; aly = NaN; rlx = NaN; rly = NaN\n"
                 "plot '%s' every ::1 using (ax($%s, $%s)):%s with lines lw 2 title 'actual', '' every ::1 using "
                 "(rx($%s, $%s, $%s)):%s with linespoints lc rgb 'black' dt 2 pt 7 ps 0.5 pi 100 title 'reference'\n",
                 csv.c_str(), col("p_x").c_str(), col(std::string("p_") + y).c_str(), col(std::string("p_") + y).c_str(),
                 col("p_ref_x").c_str(), col(std::string("p_ref_") + y).c_str(), col("phase").c_str(),
                 col(std::string("p_ref_") + y).c_str());
  }
  std::fprintf(f, "unset multiplot\n");
  if (!out.commit()) {
    std::fprintf(stderr, "omnileap-sim: %s\n", out.message());
    return false;
  }
  const std::string cmd = "gnuplot '" + script + "' 2>'" + dir + "/gnuplot.log'";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "omnileap-sim: gnuplot failed, see %s/gnuplot.log\n", dir.c_str());
    return false;
  }
  written = dir + "/torque_rr.png, " + dir + "/com_path.png";
  return true;
}

}  // namespace omnileap::simtool
