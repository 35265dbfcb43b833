// PNG plots of a closed-loop run with gnuplot (Debian's gnuplot-nox):
//  - torque of the rear-right leg's joints over one jump with the +-limit
//    lines and the phase boundaries (as the paper's Fig. 5);
//  - the CoM path from the top and from the side, reference overlaid.
#pragma once

#include <string>

#include "hil/closed_loop/jump_trial.hpp"

namespace omnileap::simtool {

// Returns false (with a message on stderr) when the script cannot be
// written or gnuplot fails. gnuplot missing: a note on stderr, no plots,
// `missing` set (not a failure: the plots are optional).
bool plotRun(const std::string& csv, const std::string& out_dir, const hil::JumpResult& first_jump,
             double landing_start, std::string& written, bool& missing);

}  // namespace omnileap::simtool
