#include "plots.hpp"

#include <cstdio>
#include <cstdlib>

#include "tick_log.hpp"

namespace omnileap::simtool {

namespace {
std::string col(const std::string& n) { return std::to_string(CsvTickLog::columnOf(n)); }
}  // namespace

bool plotRun(const std::string& csv, const std::string& dir, const hil::JumpResult& j, double landing_start,
             std::string& written) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    std::fprintf(stderr, "omnileap-sim: gnuplot not found (apt-get install gnuplot-nox): no plots\n");
    return false;
  }
  const std::string script = dir + "/plots.gp";
  FILE* f = std::fopen(script.c_str(), "w");
  if (!f) return false;
  const auto& lim = config::kRobot.limits.tau_max;
  const double t0 = j.t_command - 0.05, t1 = j.t_end;
  std::fprintf(f, "set datafile separator ','\nset key outside right\nset grid\n");
  std::fprintf(f, "set terminal pngcairo size 1100,800 font ',10'\n");
  // Torques of the rear-right leg.
  std::fprintf(f, "set output '%s/torque_rr.png'\nset multiplot layout 3,1 title 'Rear-right leg joint torque (applied), one jump'\n",
               dir.c_str());
  const char* jn[3] = {"abad", "hip", "knee"};
  for (int k = 0; k < 3; ++k) {
    std::fprintf(f, "unset arrow\nset xrange [%g:%g]\nset yrange [%g:%g]\n", t0, t1, -1.25 * lim[k], 1.25 * lim[k]);
    const double marks[3] = {j.t_push, j.t_liftoff, landing_start};
    const char* colors[3] = {"blue", "dark-red", "dark-green"};
    for (int m = 0; m < 3; ++m)
      if (marks[m] > 0)
        std::fprintf(f, "set arrow from %g, graph 0 to %g, graph 1 nohead lc rgb '%s' lw 2\n", marks[m], marks[m],
                     colors[m]);
    std::fprintf(f, "set ylabel 'RR %s [N m]'\n", jn[k]);
    std::fprintf(f,
                 "plot '%s' every ::1 using 1:%s with lines lw 2 title 'tau', '' every ::1 using 1:%s with lines dt 2 title "
                 "'tau_ff', %g with lines lc rgb 'red' dt 3 title '+limit', %g with lines lc rgb 'red' dt 3 title '-limit'\n",
                 csv.c_str(), col(std::string("tau_RR_") + jn[k]).c_str(), col(std::string("tau_ff_RR_") + jn[k]).c_str(),
                 lim[k], -lim[k]);
  }
  std::fprintf(f, "unset multiplot\nunset arrow\nset xlabel 'time [s] (blue: push start, dark red: lift-off, green: landing phase)'\n");
  // CoM path, top and side.
  std::fprintf(f, "set output '%s/com_path.png'\nset multiplot layout 1,2 title 'CoM path: actual (model truth) vs reference'\n",
               dir.c_str());
  std::fprintf(f, "set autoscale\nset size ratio -1\nset xlabel 'x [m]'\nset ylabel 'y [m]'\nset title 'top view'\n");
  std::fprintf(f, "plot '%s' every ::1 using %s:%s with lines lw 2 title 'actual', '' every ::1 using %s:%s with lines dt 2 title 'reference'\n",
               csv.c_str(), col("p_x").c_str(), col("p_y").c_str(), col("p_ref_x").c_str(), col("p_ref_y").c_str());
  std::fprintf(f, "set size noratio\nset ylabel 'z [m]'\nset title 'side view'\n");
  std::fprintf(f, "plot '%s' every ::1 using %s:%s with lines lw 2 title 'actual', '' every ::1 using %s:%s with lines dt 2 title 'reference'\n",
               csv.c_str(), col("p_x").c_str(), col("p_z").c_str(), col("p_ref_x").c_str(), col("p_ref_z").c_str());
  std::fprintf(f, "unset multiplot\n");
  std::fclose(f);
  const std::string cmd = "gnuplot '" + script + "' 2>'" + dir + "/gnuplot.log'";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "omnileap-sim: gnuplot failed, see %s/gnuplot.log\n", dir.c_str());
    return false;
  }
  written = dir + "/torque_rr.png, " + dir + "/com_path.png";
  return true;
}

}  // namespace omnileap::simtool
