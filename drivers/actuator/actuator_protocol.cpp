#include "drivers/actuator/actuator_protocol.hpp"

#include <cmath>

namespace omnileap::actuator {

namespace {

constexpr double kCodeNudge = 1e-6;  // in codes

constexpr uint32_t maxCode(int bits) { return (1u << bits) - 1u; }

bool finite(const JointCommand& c) {
  return std::isfinite(c.q_ref) && std::isfinite(c.qd_ref) && std::isfinite(c.kp) && std::isfinite(c.kd) &&
         std::isfinite(c.tau_ff);
}

bool outside(double x, double lo, double hi) { return x < lo || x > hi; }

}  // namespace

uint32_t floatToUint(double x, double lo, double hi, int bits) {
  if (!(x == x)) return 0;  // NaN
  if (x < lo) x = lo;
  if (x > hi) x = hi;
  const double steps = double(maxCode(bits));
  // Same order of operations as the firmware: (x - min) * steps / span,
  // then truncation as in float_to_uint's (int) cast. The 1e-6-code nudge
  // only matters within a millionth of a step below a code boundary: it makes
  // encode(decode(code)) == code for every code (pure truncation loses one
  // code for ~8 % of the 16-bit positions, because code * span / steps * steps
  // / span comes back as code - 1e-12).
  const double scaled = (x - lo) * steps / (hi - lo) + kCodeNudge;
  if (!(scaled > 0.0)) return 0;  // also catches span == 0 (NaN)
  if (scaled >= steps) return maxCode(bits);
  return uint32_t(scaled);
}

double uintToFloat(uint32_t code, double lo, double hi, int bits) {
  return double(code) * (hi - lo) / double(maxCode(bits)) + lo;
}

double quantStep(double lo, double hi, int bits) { return (hi - lo) / double(maxCode(bits)); }

uint8_t encodeCommand(const JointCommand& in, const ActuatorProtocol& pr, uint8_t motor_id, can::CanFrame& out) {
  uint8_t flags = kEncodeOk;
  JointCommand c = in;
  if (!finite(c)) {
    c = JointCommand{};  // p 0, v 0, kp 0, kd 0, t 0: no torque
    flags |= kEncodeNonFinite;
  }
  if (outside(c.q_ref, pr.p_min, pr.p_max) || outside(c.qd_ref, pr.v_min, pr.v_max) ||
      outside(c.kp, pr.kp_min, pr.kp_max) || outside(c.kd, pr.kd_min, pr.kd_max) ||
      outside(c.tau_ff, pr.t_min, pr.t_max))
    flags |= kEncodeClamped;
  const uint32_t p = floatToUint(c.q_ref, pr.p_min, pr.p_max, kPosBits);
  const uint32_t v = floatToUint(c.qd_ref, pr.v_min, pr.v_max, kVelBits);
  const uint32_t kp = floatToUint(c.kp, pr.kp_min, pr.kp_max, kGainBits);
  uint32_t kd = floatToUint(c.kd, pr.kd_min, pr.kd_max, kGainBits);
  const uint32_t t = floatToUint(c.tau_ff, pr.t_min, pr.t_max, kTorqueBits);
  // All-ones p/v/kp/kd with t = 0xFFC..0xFFE is a special frame on the wire.
  if (p == 0xFFFFu && v == 0xFFFu && kp == 0xFFFu && kd == 0xFFFu && t >= 0xFFCu && t <= 0xFFEu) {
    kd -= 1;
    flags |= kEncodeAvoidedSpecial;
  }
  out = can::CanFrame{};
  out.id = motor_id;
  out.dlc = 8;
  out.data[0] = uint8_t(p >> 8);
  out.data[1] = uint8_t(p & 0xFFu);
  out.data[2] = uint8_t(v >> 4);
  out.data[3] = uint8_t(((v & 0xFu) << 4) | (kp >> 8));
  out.data[4] = uint8_t(kp & 0xFFu);
  out.data[5] = uint8_t(kd >> 4);
  out.data[6] = uint8_t(((kd & 0xFu) << 4) | (t >> 8));
  out.data[7] = uint8_t(t & 0xFFu);
  return flags;
}

bool decodeCommand(const can::CanFrame& f, const ActuatorProtocol& pr, JointCommand& out) {
  if (f.dlc != 8 || f.rtr || f.error || f.extended) return false;
  if (specialKind(f) != SpecialCommand::kNone) return false;
  const uint8_t* d = f.data;
  const uint32_t p = (uint32_t(d[0]) << 8) | d[1];
  const uint32_t v = (uint32_t(d[2]) << 4) | (uint32_t(d[3]) >> 4);
  const uint32_t kp = ((uint32_t(d[3]) & 0xFu) << 8) | d[4];
  const uint32_t kd = (uint32_t(d[5]) << 4) | (uint32_t(d[6]) >> 4);
  const uint32_t t = ((uint32_t(d[6]) & 0xFu) << 8) | d[7];
  out.q_ref = uintToFloat(p, pr.p_min, pr.p_max, kPosBits);
  out.qd_ref = uintToFloat(v, pr.v_min, pr.v_max, kVelBits);
  out.kp = uintToFloat(kp, pr.kp_min, pr.kp_max, kGainBits);
  out.kd = uintToFloat(kd, pr.kd_min, pr.kd_max, kGainBits);
  out.tau_ff = uintToFloat(t, pr.t_min, pr.t_max, kTorqueBits);
  return true;
}

const char* decodeStatusName(DecodeStatus s) {
  switch (s) {
    case DecodeStatus::kOk: return "ok";
    case DecodeStatus::kWrongId: return "not addressed to the master ID";
    case DecodeStatus::kWrongDlc: return "reply length is not 6 or 7 bytes";
    case DecodeStatus::kNotData: return "remote or error frame";
    case DecodeStatus::kUnknownMotor: return "no joint has this bus and motor ID";
  }
  return "unknown status";
}

DecodeStatus decodeReply(const can::CanFrame& f, const ActuatorProtocol& pr, MotorReply& out) {
  if (f.rtr || f.error) return DecodeStatus::kNotData;
  if (f.extended || f.id != pr.master_id) return DecodeStatus::kWrongId;
  if (f.dlc != 6 && f.dlc != 7) return DecodeStatus::kWrongDlc;
  const uint8_t* d = f.data;
  const uint32_t p = (uint32_t(d[1]) << 8) | d[2];
  const uint32_t v = (uint32_t(d[3]) << 4) | (uint32_t(d[4]) >> 4);
  const uint32_t i = ((uint32_t(d[4]) & 0xFu) << 8) | d[5];
  out.motor_id = d[0];
  out.position = uintToFloat(p, pr.p_min, pr.p_max, kPosBits);
  out.velocity = uintToFloat(v, pr.v_min, pr.v_max, kVelBits);
  out.torque = uintToFloat(i, pr.t_min, pr.t_max, kTorqueBits);
  out.has_vbus = f.dlc == 7;
  out.vbus = out.has_vbus ? uintToFloat(d[6], pr.vbus_min, pr.vbus_max, kVbusBits) : 0.0;
  return DecodeStatus::kOk;
}

void encodeReply(const MotorReply& r, const ActuatorProtocol& pr, bool with_vbus, can::CanFrame& out) {
  const uint32_t p = floatToUint(r.position, pr.p_min, pr.p_max, kPosBits);
  const uint32_t v = floatToUint(r.velocity, pr.v_min, pr.v_max, kVelBits);
  const uint32_t i = floatToUint(r.torque, pr.t_min, pr.t_max, kTorqueBits);
  out = can::CanFrame{};
  out.id = pr.master_id;
  out.dlc = with_vbus ? 7 : 6;
  out.data[0] = r.motor_id;
  out.data[1] = uint8_t(p >> 8);
  out.data[2] = uint8_t(p & 0xFFu);
  out.data[3] = uint8_t(v >> 4);
  out.data[4] = uint8_t(((v & 0xFu) << 4) | (i >> 8));
  out.data[5] = uint8_t(i & 0xFFu);
  if (with_vbus) out.data[6] = uint8_t(floatToUint(r.vbus, pr.vbus_min, pr.vbus_max, kVbusBits));
}

void encodeSpecial(SpecialCommand c, uint8_t motor_id, can::CanFrame& out) {
  out = can::CanFrame{};
  out.id = motor_id;
  out.dlc = 8;
  for (int k = 0; k < 7; ++k) out.data[k] = 0xFF;
  out.data[7] = uint8_t(c);
}

SpecialCommand specialKind(const can::CanFrame& f) {
  if (f.dlc != 8 || f.rtr || f.error) return SpecialCommand::kNone;
  for (int k = 0; k < 7; ++k)
    if (f.data[k] != 0xFF) return SpecialCommand::kNone;
  switch (f.data[7]) {
    case 0xFC: return SpecialCommand::kEnterMotorMode;
    case 0xFD: return SpecialCommand::kExitMotorMode;
    case 0xFE: return SpecialCommand::kSetZero;
    default: return SpecialCommand::kNone;
  }
}

const char* specialName(SpecialCommand c) {
  switch (c) {
    case SpecialCommand::kNone: return "none";
    case SpecialCommand::kEnterMotorMode: return "enter_motor_mode";
    case SpecialCommand::kExitMotorMode: return "exit_motor_mode";
    case SpecialCommand::kSetZero: return "set_zero";
  }
  return "unknown";
}

}  // namespace omnileap::actuator
