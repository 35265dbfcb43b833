// canlog decode: Mini Cheetah actuator traffic and IMU frames as a table or CSV.
// Interface -> bus from the config's default interface names, omnileap-fw's
// own log names (sim0.., slcan0..) and vcan0.. (or --bus);
// actuator values are shown in JOINT space through config::kCanMap.
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "drivers/actuator/actuator_bus_map.hpp"
#include "drivers/imu/imu_frames.hpp"
#include "omnileap_config.hpp"
#include "platform/parse_number.hpp"
#include "tools/canlog/subcommands.hpp"

namespace canlog_tool {

using namespace omnileap;
using namespace omnileap::canlog;

namespace {

struct Row {
  std::string kind, joint, extra;
  bool has_q = false, has_qd = false, has_gains = false, has_tau = false;
  double q = 0, qd = 0, kp = 0, kd = 0, tau = 0;
};

Row classify(const can::CanFrame& f, int bus, const actuator::ActuatorBusMap& map) {
  Row r;
  r.kind = "other";
  if (f.error) {
    r.kind = "error_frame";
    return r;
  }
  if (f.rtr) {
    r.kind = "remote";
    return r;
  }
  // IMU frames are recognised by ID on any interface.
  imu::ImuFramePayload p;
  const imu::ImuDecodeStatus is = imu::decodeImuFrame(f, config::kImuCan, p);
  if (is != imu::ImuDecodeStatus::kNotImu) {
    char b[160];
    if (is != imu::ImuDecodeStatus::kOk) {
      r.kind = "imu_malformed";
      r.extra = imu::imuDecodeStatusName(is);
    } else if (p.kind == imu::ImuFrameKind::kQuat) {
      r.kind = "imu_quat";
      std::snprintf(b, sizeof b, "seq=%u w=%.4f x=%.4f y=%.4f z=%.4f", unsigned(p.sequence), p.v[0], p.v[1], p.v[2],
                    p.v[3]);
      r.extra = b;
    } else {
      r.kind = imu::imuFrameKindName(p.kind);
      std::snprintf(b, sizeof b, "seq=%u x=%.4f y=%.4f z=%.4f %s", unsigned(p.sequence), p.v[0], p.v[1], p.v[2],
                    p.kind == imu::ImuFrameKind::kGyro ? "rad/s" : "m/s^2");
      r.extra = b;
    }
    return r;
  }
  if (bus < 0) return r;
  const config::ActuatorProtocol& pr = map.protocol();
  if (!f.extended && f.id == pr.master_id) {
    actuator::MotorReply rep;
    const actuator::DecodeStatus s = actuator::decodeReply(f, pr, rep);
    if (s != actuator::DecodeStatus::kOk) {
      r.kind = "reply_malformed";
      r.extra = actuator::decodeStatusName(s);
      return r;
    }
    const int j = map.jointOf(bus, rep.motor_id);
    if (j < 0) {
      r.kind = "reply_unmapped";
      r.extra = "motor " + std::to_string(rep.motor_id);
      return r;
    }
    r.kind = "reply";
    r.joint = actuator::jointName(j);
    map.toJoint(j, rep, r.q, r.qd, r.tau);
    r.has_q = r.has_qd = r.has_tau = true;
    if (rep.has_vbus) {
      char b[48];
      std::snprintf(b, sizeof b, "vbus=%.2f V", rep.vbus);
      r.extra = b;
    }
    return r;
  }
  const int j = f.extended ? -1 : map.jointOf(bus, f.id);
  if (j < 0) return r;
  r.joint = actuator::jointName(j);
  const actuator::SpecialCommand sp = actuator::specialKind(f);
  if (sp != actuator::SpecialCommand::kNone) {
    r.kind = actuator::specialName(sp);
    return r;
  }
  JointCommand mc;
  if (!actuator::decodeCommand(f, pr, mc)) {
    r.kind = "cmd_malformed";
    r.extra = "command length is not 8 bytes";
    return r;
  }
  const JointCommand jc = map.toJointCommand(j, mc);
  r.kind = "cmd";
  r.q = jc.q_ref;
  r.qd = jc.qd_ref;
  r.kp = jc.kp;
  r.kd = jc.kd;
  r.tau = jc.tau_ff;
  r.has_q = r.has_qd = r.has_gains = r.has_tau = true;
  return r;
}

std::string idText(const can::CanFrame& f) {
  char b[16];
  if (f.error) std::snprintf(b, sizeof b, "%08X", unsigned(f.id | kCanErrFlag));
  else if (f.extended) std::snprintf(b, sizeof b, "%08X", unsigned(f.id));
  else std::snprintf(b, sizeof b, "%03X", unsigned(f.id));
  return b;
}

}  // namespace

int runDecode(const CommonArgs& a) {
  std::map<std::string, int> bus_of;
  // Default names: the config's interfaces, and the names omnileap-fw gives
  // its buses in its own --log-can log (sim0.. with --sim, slcan0.. with
  // --slcan) and the VM test's vcan0..; --bus overrides any of them.
  for (int b = 0; b < config::kNumCanBuses; ++b) {
    bus_of[config::kCanMap.default_interfaces[b]] = b;
    for (const char* prefix : {"sim", "slcan", "vcan"}) bus_of[prefix + std::to_string(b)] = b;
  }
  for (const std::string& s : a.buses) {
    const size_t eq = s.find('=');
    long long n = -1;
    if (eq == std::string::npos || eq == 0 ||
        platform::parseWhole(s.c_str() + eq + 1, 0, config::kNumCanBuses - 1, n) != platform::NumError::kOk) {
      std::fprintf(stderr, "canlog decode: --bus %s: expected IF=N with N in 0..%d\n", s.c_str(),
                   config::kNumCanBuses - 1);
      return 2;
    }
    bus_of[s.substr(0, eq)] = int(n);
  }
  const actuator::ActuatorBusMap map(config::kCanMap, config::kProtocol);
  if (map.validate() != actuator::MapError::kMapOk) {
    std::fprintf(stderr, "canlog decode: config CAN map invalid at joint %d: %s\n", map.errorJoint(),
                 actuator::mapErrorName(map.validate()));
    return 2;
  }
  if (a.csv) std::printf("time_s,interface,bus,id,kind,joint,q,qd,kp,kd,tau,extra\n");
  else
    std::printf("%-18s %-8s %3s %-8s %-16s %-8s %9s %9s %8s %7s %8s  %s\n", "time_s", "iface", "bus", "id", "kind",
                "joint", "q", "qd", "kp", "kd", "tau", "extra");
  InputTotals t;
  for (const std::string& path : a.files) {
    const bool ok = readLog(
        path, a.input,
        [&](const LogRecord& rec, const char*, size_t) {
          const auto it = bus_of.find(rec.ifname);
          const int bus = it == bus_of.end() ? -1 : it->second;
          const Row r = classify(rec.frame, bus, map);
          char ts[40];
          std::snprintf(ts, sizeof ts, "%llu.%0*u", (unsigned long long)rec.sec, int(rec.frac_digits),
                        unsigned(rec.frac));
          const std::string bus_s = bus < 0 ? (a.csv ? "" : "-") : std::to_string(bus);
          auto num = [&](bool has, double v, int width, int prec) {
            char b[32];
            if (!has) return std::string(a.csv ? "" : "-");
            if (a.csv) std::snprintf(b, sizeof b, "%.6f", v);
            else std::snprintf(b, sizeof b, "%*.*f", width, prec, v);
            return std::string(b);
          };
          if (a.csv) {
            std::printf("%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,\"%s\"\n", ts, rec.ifname, bus_s.c_str(),
                        idText(rec.frame).c_str(), r.kind.c_str(), r.joint.c_str(), num(r.has_q, r.q, 0, 0).c_str(),
                        num(r.has_qd, r.qd, 0, 0).c_str(), num(r.has_gains, r.kp, 0, 0).c_str(),
                        num(r.has_gains, r.kd, 0, 0).c_str(), num(r.has_tau, r.tau, 0, 0).c_str(), r.extra.c_str());
          } else {
            std::printf("%-18s %-8s %3s %-8s %-16s %-8s %9s %9s %8s %7s %8s  %s\n", ts, rec.ifname, bus_s.c_str(),
                        idText(rec.frame).c_str(), r.kind.c_str(), r.joint.empty() ? "-" : r.joint.c_str(),
                        num(r.has_q, r.q, 9, 4).c_str(), num(r.has_qd, r.qd, 9, 3).c_str(),
                        num(r.has_gains, r.kp, 8, 2).c_str(), num(r.has_gains, r.kd, 7, 3).c_str(),
                        num(r.has_tau, r.tau, 8, 3).c_str(), r.extra.c_str());
          }
        },
        [](const char*, size_t) {}, t);
    if (!ok && (t.stopped || t.open_failed)) break;
  }
  std::fflush(stdout);
  if (t.errors) std::fprintf(stderr, "canlog decode: %llu malformed lines\n", (unsigned long long)t.errors);
  return exitStatus(t);
}

}  // namespace canlog_tool
