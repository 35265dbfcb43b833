#include "tick_log.hpp"

#include <chrono>
#include <vector>

namespace omnileap::simtool {

namespace {
const char* kLegs[4] = {"FR", "FL", "RR", "RL"};
const char* kJoints[3] = {"abad", "hip", "knee"};

std::vector<std::string> header() {
  std::vector<std::string> h = {"t", "phase"};
  for (const char* g : {"p_ref", "p", "v_ref", "v", "p_est", "v_est"})
    for (const char* a : {"x", "y", "z"}) h.push_back(std::string(g) + "_" + a);
  for (const char* a : {"roll", "pitch", "yaw"}) h.push_back(a);
  for (const char* g : {"foot", "grf"})
    for (const char* leg : kLegs)
      for (const char* a : {"x", "y", "z"}) h.push_back(std::string(g) + "_" + leg + "_" + a);
  for (const char* g : {"q", "qd", "tau", "tau_ff"})
    for (const char* leg : kLegs)
      for (const char* j : kJoints) h.push_back(std::string(g) + "_" + leg + "_" + j);
  h.push_back("body_contact");
  return h;
}
}  // namespace

int CsvTickLog::columnOf(const std::string& name) {
  const auto h = header();
  for (size_t i = 0; i < h.size(); ++i)
    if (h[i] == name) return int(i) + 1;
  return -1;
}

bool CsvTickLog::open(const std::string& path) {
  if (!out_.open(path.c_str())) return false;
  f_ = out_.stream();
  const auto h = header();
  for (size_t i = 0; i < h.size(); ++i) std::fprintf(f_, "%s%s", i ? "," : "", h[i].c_str());
  std::fprintf(f_, "\n");
  return true;
}

namespace {
// Adds the wall time of one scope to an accumulator.
struct ScopeTimer {
  explicit ScopeTimer(double& acc) : acc_(acc), t0_(std::chrono::steady_clock::now()) {}
  ~ScopeTimer() { acc_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  double& acc_;
  std::chrono::steady_clock::time_point t0_;
};
}  // namespace

void CsvTickLog::onTick(const hil::TickRecord& r) {
  if (!f_) return;
  if (std::ferror(f_)) {  // a write failed (disk full): stop formatting, close() reports it
    f_ = nullptr;
    return;
  }
  const ScopeTimer timer(seconds_);
  std::fprintf(f_, "%.4f,%d", r.t + offset_, int(r.phase));
  auto v3 = [&](const Vec3& v) { std::fprintf(f_, ",%.6g,%.6g,%.6g", v.x(), v.y(), v.z()); };
  v3(r.p_ref);
  v3(r.p_true);
  v3(r.v_ref);
  v3(r.v_true);
  v3(r.p_est);
  v3(r.v_est);
  v3(r.rpy);
  for (const auto& f : r.foot_world) v3(f);
  for (const auto& f : r.grf) v3(f);
  for (const Vec12* v : {&r.q, &r.qd, &r.tau, &r.tau_ff})
    for (int j = 0; j < 12; ++j) std::fprintf(f_, ",%.6g", (*v)[j]);
  std::fprintf(f_, ",%d\n", r.body_contact ? 1 : 0);
}

bool CsvTickLog::close() {
  const ScopeTimer timer(seconds_);
  f_ = nullptr;
  return out_.commit();
}

}  // namespace omnileap::simtool
