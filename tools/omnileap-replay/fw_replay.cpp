#include "fw_replay.hpp"

#include <cmath>
#include <cstdio>
#include <memory>

#include "comma_list.hpp"
#include "drivers/actuator/actuator_bus_map.hpp"
#include "firmware/app/firmware_app.hpp"
#include "omnileap_config.hpp"
#include "platform/clock.hpp"
#include "platform/parse_number.hpp"
#include "replay_bus.hpp"

namespace replay {

using namespace omnileap;

namespace {

constexpr const char* kProg = "omnileap-replay fw";
constexpr int kFields = 5;
const char* const kFieldName[kFields] = {"q_ref", "qd_ref", "kp", "kd", "tau_ff"};

// The firmware's clock during a replay: the tick's start, k x period, so
// every stage takes 0 ns (no overrun, no jitter): the outcome depends on the
// recorded frames only.
class TickClock final : public platform::Clock {
 public:
  int64_t now_ns() override { return t_; }
  void set(int64_t t) { t_ = t; }

 private:
  int64_t t_ = 0;
};

struct Decoded {
  std::string text;  // "cmd FR_knee q_ref=..." / "enter_motor_mode FR_knee" / "frame"
  int joint = -1;
  bool cmd = false;
  double v[kFields] = {0, 0, 0, 0, 0};
};

std::string frameText(const can::CanFrame& f) {
  char b[64];
  int n = f.error ? std::snprintf(b, sizeof b, "%08X#", unsigned(f.id | 0x20000000u))
          : f.extended ? std::snprintf(b, sizeof b, "%08X#", unsigned(f.id))
                       : std::snprintf(b, sizeof b, "%03X#", unsigned(f.id));
  if (f.rtr) {
    std::snprintf(b + n, sizeof b - size_t(n), "R%u", unsigned(f.dlc));
  } else {
    for (int i = 0; i < f.dlc && i < 8; ++i) n += std::snprintf(b + n, sizeof b - size_t(n), "%02X", f.data[i]);
  }
  return b;
}

Decoded decodeSent(const actuator::ActuatorBusMap& m, int bus, const can::CanFrame& f) {
  Decoded d;
  d.text = "frame (not a command to a motor of this bus)";
  if (f.error || f.rtr || f.extended || bus >= config::kNumCanBuses) return d;
  d.joint = m.jointOf(bus, f.id);
  if (d.joint < 0) return d;
  const actuator::SpecialCommand sp = actuator::specialKind(f);
  if (sp != actuator::SpecialCommand::kNone) {
    d.text = std::string(actuator::specialName(sp)) + " " + actuator::jointName(d.joint);
    return d;
  }
  JointCommand mc;
  if (!actuator::decodeCommand(f, m.protocol(), mc)) {
    d.text = std::string("malformed command ") + actuator::jointName(d.joint);
    return d;
  }
  const JointCommand jc = m.toJointCommand(d.joint, mc);
  d.cmd = true;
  d.v[0] = jc.q_ref;
  d.v[1] = jc.qd_ref;
  d.v[2] = jc.kp;
  d.v[3] = jc.kd;
  d.v[4] = jc.tau_ff;
  char b[200];
  std::snprintf(b, sizeof b, "cmd %-8s q_ref=%+.5f qd_ref=%+.4f kp=%.3f kd=%.4f tau_ff=%+.4f", actuator::jointName(d.joint),
                jc.q_ref, jc.qd_ref, jc.kp, jc.kd, jc.tau_ff);
  d.text = b;
  return d;
}

const RecFrame* findCommand(const std::vector<RecFrame>& v, int bus, uint32_t id) {
  for (const RecFrame& r : v)
    if (r.bus == bus && !r.frame.error && !r.frame.extended && r.frame.id == id) return &r;
  return nullptr;
}

std::string replyText(const actuator::ActuatorBusMap& m, const std::vector<RecFrame>& robot, int joint) {
  for (const RecFrame& r : robot) {
    JointSensors s;
    int j = -1;
    if (m.decode(r.bus, r.frame, s, &j) == actuator::DecodeStatus::kOk && j == joint) {
      char b[96];
      std::snprintf(b, sizeof b, "q=%+.5f qd=%+.4f tau=%+.4f", s.q[j], s.qd[j], s.tau[j]);
      return b;
    }
  }
  return "(no reply read)";
}

std::vector<RecFrame> onBus(const std::vector<RecFrame>& v, int bus) {
  std::vector<RecFrame> out;
  for (const RecFrame& r : v)
    if (r.bus == bus) out.push_back(r);
  return out;
}

struct FieldStats {
  double max = 0.0, sum_sq = 0.0;
  int64_t max_tick = -1, n = 0;
  void add(double d, int64_t tick) {
    const double a = std::fabs(d);
    if (a > max || max_tick < 0) {
      max = a;
      max_tick = tick;
    }
    sum_sq += d * d;
    ++n;
  }
};

}  // namespace

bool parseTolerances(const std::string& text, Tolerances& t, std::string& err) {
  for (const std::string& item : splitCommaList(text)) {
    const size_t eq = item.find('=');
    double v = 0;
    const std::string key = eq == std::string::npos ? item : item.substr(0, eq);
    double* dst = key == "q_ref" ? &t.q : key == "qd_ref" ? &t.qd : key == "kp" ? &t.kp : key == "kd" ? &t.kd
                  : key == "tau_ff" ? &t.tau : nullptr;
    if (!dst || eq == std::string::npos ||
        platform::parseReal(item.c_str() + eq + 1, 0.0, 1e6, v) != platform::NumError::kOk) {
      err = "'" + item + "': expected FIELD=VALUE with FIELD one of q_ref, qd_ref, kp, kd, tau_ff and VALUE in 0..1e6";
      return false;
    }
    *dst = v;
  }
  return true;
}

int replayIntoFirmware(const Recording& rec, const FwReplayOptions& o) {
  const std::string cfg_name = rec.get("config");
  if (!cfg_name.empty() && cfg_name != config::kConfigName) {
    std::fprintf(stderr, "%s: %s was recorded with config %s; this omnileap-replay is built for %s (make CONFIG=%s)\n",
                 kProg, rec.path.c_str(), cfg_name.c_str(), config::kConfigName, cfg_name.c_str());
    return 2;
  }
  // The run the recording was made with: its header, or the options.
  std::string program = o.program_set ? o.program : rec.get("program", "none");
  fw::AppConfig cfg;
  if (!program.empty() && program != "none") {
    char err[320];
    if (!fw::parseJumpProgram(program.c_str(), cfg.program, err, sizeof err)) {
      std::fprintf(stderr, "%s: program '%s': %s\n", kProg, program.c_str(), err);
      return 2;
    }
  }
  double dwell = 0.5;
  if (o.dwell >= 0) dwell = o.dwell;
  else if (rec.header.count("dwell-s") &&
           platform::parseReal(rec.get("dwell-s").c_str(), 0.0, 60.0, dwell) != platform::NumError::kOk) {
    std::fprintf(stderr, "%s: %s: header line '# dwell-s: %s' is not 0..60\n", kProg, rec.path.c_str(),
                 rec.get("dwell-s").c_str());
    return 2;
  }
  cfg.program.dwell_s = dwell;
  cfg.program.repeat = o.repeat >= 0 ? o.repeat == 1 : rec.get("repeat", "0") == "1";
  long long hold = config::kStartup.hold_ticks;
  if (o.startup_hold > 0) hold = o.startup_hold;
  else if (rec.header.count("startup-hold") &&
           platform::parseWhole(rec.get("startup-hold").c_str(), 1, 100000, hold) != platform::NumError::kOk) {
    std::fprintf(stderr, "%s: %s: header line '# startup-hold: %s' is not 1..100000\n", kProg, rec.path.c_str(),
                 rec.get("startup-hold").c_str());
    return 2;
  }
  cfg.startup.hold_ticks = int(hold);
  cfg.rings = nullptr;
  cfg.log_frames = cfg.log_rows = false;

  std::vector<std::unique_ptr<ReplayBus>> bus;
  can::CanBus* ptr[fw::kIoBuses];
  for (int b = 0; b < fw::kIoBuses; ++b) {
    bus.push_back(std::make_unique<ReplayBus>(rec.bus_name[b].empty() ? "bus" + std::to_string(b) : rec.bus_name[b]));
    ptr[b] = bus.back().get();
  }
  TickClock clock;
  auto app = std::make_unique<fw::FirmwareApp>(ptr, clock, cfg);
  const actuator::ActuatorBusMap map(config::kCanMap, config::kProtocol);

  const int64_t total = int64_t(rec.ticks.size());
  const int64_t n_ticks = rec.lost_at_tick >= 0 ? rec.lost_at_tick : total;
  const double P = double(rec.period_ns);
  std::printf("%s: %s: %lld ticks (tick-time: %s, %lld us per tick), %llu frames sent by the firmware, %llu robot-side; "
              "program %s, dwell %g s, start-up hold %lld ticks; %s mode\n",
              kProg, rec.path.c_str(), (long long)total, rec.tick_time.c_str(), (long long)(rec.period_ns / 1000),
              (unsigned long long)rec.fw_frames, (unsigned long long)rec.robot_frames, program.c_str(), dwell, hold,
              o.tolerance ? "tolerance" : "exact");
  if (!rec.has_header)
    std::printf("%s: no omnileap header: a plain candump log, ticks %s (%s)\n", kProg,
                rec.tick_time == "plain-bus" ? "counted from the firmware's bursts" : "cut from the timestamps",
                rec.tick_time.c_str());
  if (rec.lost_at_tick >= 0)
    std::printf("%s: the log lost frames at tick %lld (a '# lost' marker): compared ticks 0..%lld only\n", kProg,
                (long long)rec.lost_at_tick, (long long)rec.lost_at_tick - 1);
  std::vector<std::vector<RecFrame>> replayed{static_cast<size_t>(n_ticks)};
  FieldStats stats[kNumJoints][kFields];
  int64_t compared_cmds = 0;

  auto printContext = [&](int64_t k, int b, const can::CanFrame& f) {
    const int j = (!f.error && !f.extended && b < config::kNumCanBuses) ? map.jointOf(b, f.id) : -1;
    const int64_t from = k - o.context < 0 ? 0 : k - o.context;
    if (j < 0) {
      std::printf("context: frames on bus %d, ticks %lld..%lld (recorded / replayed):\n", b, (long long)from, (long long)k);
      for (int64_t t = from; t <= k; ++t)
        std::printf("  tick %lld: %zu / %zu\n", (long long)t, onBus(rec.ticks[size_t(t)].fw, b).size(),
                    onBus(replayed[size_t(t)], b).size());
      return;
    }
    std::printf("context: joint %s (bus %d, motor ID %03X), ticks %lld..%lld:\n", actuator::jointName(j), b,
                unsigned(f.id), (long long)from, (long long)k);
    for (int64_t t = from; t <= k; ++t) {
      const RecFrame* r = findCommand(rec.ticks[size_t(t)].fw, b, f.id);
      const RecFrame* p = findCommand(replayed[size_t(t)], b, f.id);
      std::printf("  tick %lld  reply read: %s\n", (long long)t, replyText(map, rec.ticks[size_t(t)].robot, j).c_str());
      std::printf("    recorded %-20s %s\n", r ? frameText(r->frame).c_str() : "-",
                  r ? decodeSent(map, b, r->frame).text.c_str() : "(none)");
      std::printf("    replayed %-20s %s%s\n", p ? frameText(p->frame).c_str() : "-",
                  p ? decodeSent(map, b, p->frame).text.c_str() : "(none)",
                  r && p && !r->frame.sameContent(p->frame) ? "   <- differs" : "");
    }
  };

  auto printSummary = [&](int64_t upto) {
    std::printf("per-joint differences, replayed - recorded, ticks 0..%lld (%lld commands compared): max |d|@tick/RMS\n",
                (long long)upto, (long long)compared_cmds);
    std::printf("  %-8s", "joint");
    for (int fi = 0; fi < kFields; ++fi) std::printf(" %20s", kFieldName[fi]);
    std::printf("\n");
    for (int j = 0; j < kNumJoints; ++j) {
      std::printf("  %-8s", actuator::jointName(j));
      for (int fi = 0; fi < kFields; ++fi) {
        const FieldStats& s = stats[j][fi];
        char c[64];
        std::snprintf(c, sizeof c, "%.3g@%lld/%.3g", s.max, (long long)(s.max_tick < 0 ? 0 : s.max_tick),
                      s.n ? std::sqrt(s.sum_sq / double(s.n)) : 0.0);
        std::printf(" %20s", c);
      }
      std::printf("\n");
    }
  };

  const double tol[kFields] = {o.tol.q, o.tol.qd, o.tol.kp, o.tol.kd, o.tol.tau};
  for (int64_t k = 0; k < n_ticks; ++k) {
    const TickTraffic& tt = rec.ticks[size_t(k)];
    for (const RecFrame& r : tt.robot) bus[size_t(r.bus)]->push(r.frame);
    const int64_t t = int64_t(double(k) * P);
    clock.set(t);
    app->tick(t);
    for (int b = 0; b < fw::kIoBuses; ++b) {
      for (const can::CanFrame& f : bus[size_t(b)]->sent()) {
        RecFrame rf;
        rf.bus = b;
        rf.frame = f;
        replayed[size_t(k)].push_back(rf);
      }
      bus[size_t(b)]->sent().clear();
    }
    for (int b = 0; b < fw::kIoBuses; ++b) {
      const std::vector<RecFrame> rv = onBus(tt.fw, b), pv = onBus(replayed[size_t(k)], b);
      const size_t n = rv.size() > pv.size() ? rv.size() : pv.size();
      for (size_t i = 0; i < n; ++i) {
        const bool have_r = i < rv.size(), have_p = i < pv.size();
        const bool same = have_r && have_p && rv[i].frame.sameContent(pv[i].frame);
        std::string beyond;  // tolerance mode: why this difference is beyond tolerance
        if (o.tolerance && have_r && have_p) {
          const Decoded dr = decodeSent(map, b, rv[i].frame), dp = decodeSent(map, b, pv[i].frame);
          if (dr.cmd && dp.cmd && dr.joint == dp.joint) {
            ++compared_cmds;
            for (int fi = 0; fi < kFields; ++fi) {
              const double d = dp.v[fi] - dr.v[fi];
              stats[dr.joint][fi].add(d, k);
              if (std::fabs(d) > tol[fi] && beyond.empty()) {
                char c[200];
                std::snprintf(c, sizeof c, "%s %s: recorded %.6g, replayed %.6g, |d| = %.3g > %.3g",
                              actuator::jointName(dr.joint), kFieldName[fi], dr.v[fi], dp.v[fi], std::fabs(d), tol[fi]);
                beyond = c;
              }
            }
          } else if (!same) {
            beyond = "not two commands to the same joint (only commands are compared within tolerances)";
          }
        } else if (o.tolerance && !same) {
          beyond = have_r ? "the firmware did not send this frame" : "the firmware sent a frame the recording does not have";
        }
        if (same && beyond.empty()) continue;
        if (o.tolerance && beyond.empty()) continue;
        // A difference that counts.
        const can::CanFrame& f = have_r ? rv[i].frame : pv[i].frame;
        std::printf("%s: first difference%s at tick %lld (t = %.3f s), bus %d (%s), frame %zu of the tick on that bus:\n",
                    kProg, o.tolerance ? " beyond tolerance" : "", (long long)k, double(k) * P * 1e-9, b,
                    bus[size_t(b)]->name(), i);
        if (have_r)
          std::printf("  recorded (line %llu): %-20s %s\n", (unsigned long long)rv[i].line, frameText(rv[i].frame).c_str(),
                      decodeSent(map, b, rv[i].frame).text.c_str());
        else
          std::printf("  recorded: (no frame)\n");
        if (have_p)
          std::printf("  replayed:         %-20s %s\n", frameText(pv[i].frame).c_str(),
                      decodeSent(map, b, pv[i].frame).text.c_str());
        else
          std::printf("  replayed: (no frame)\n");
        if (!beyond.empty()) std::printf("  %s\n", beyond.c_str());
        printContext(k, b, f);
        if (o.tolerance) {
          printSummary(k);
          std::printf("%s: from tick %lld on the comparison no longer means anything: the recorded robot never "
                      "received the replayed commands (closed-loop divergence); compared ticks 0..%lld\n",
                      kProg, (long long)k, (long long)k - 1);
        }
        std::printf("%s: DIFFERENT at tick %lld, bus %d, %s\n", kProg, (long long)k, b,
                    decodeSent(map, b, f).joint >= 0 ? actuator::jointName(decodeSent(map, b, f).joint) : "no joint");
        return 1;
      }
    }
  }
  uint64_t sent = 0;
  for (const auto& v : replayed) sent += v.size();
  if (o.tolerance) {
    printSummary(n_ticks - 1);
    std::printf("%s: within tolerance (q_ref %g rad, qd_ref %g rad/s, kp %g, kd %g, tau_ff %g N m): %lld ticks, %llu frames\n",
                kProg, o.tol.q, o.tol.qd, o.tol.kp, o.tol.kd, o.tol.tau, (long long)n_ticks, (unsigned long long)sent);
  } else {
    std::printf("%s: MATCH: %lld ticks, %llu frames sent by the firmware, bit-identical to the recording\n", kProg,
                (long long)n_ticks, (unsigned long long)sent);
  }
  return 0;
}

}  // namespace replay
