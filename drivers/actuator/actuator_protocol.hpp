// Mini Cheetah actuator CAN protocol (Ben Katz motorcontrol firmware):
// command frames (host -> motor), reply frames (motor -> host) and the three
// special mode frames, all in motor space. Joint-space mapping lives in
// actuator_bus_map.hpp. Pure functions, no heap, no clock.
//
// Quantisation follows the firmware's float_to_uint / uint_to_float: linear
// over [min, max] with 2^bits - 1 steps, and the encoder TRUNCATES
// ((x - min) * steps / span, then integer cast), so a value is decoded at
// or below itself, within one step. Inputs are clamped to [min, max] first.
// One deviation: 1e-6 of a code is added before truncating so that
// re-encoding a decoded value always gives the same code back.
#pragma once

#include <cstdint>

#include "linker-free-config/params/config_types.hpp"
#include "interface/robot_io.hpp"
#include "drivers/can/can_frame.hpp"

namespace omnileap::actuator {

using config::ActuatorProtocol;

// Field widths on the wire.
inline constexpr int kPosBits = 16;
inline constexpr int kVelBits = 12;
inline constexpr int kGainBits = 12;   // kp and kd
inline constexpr int kTorqueBits = 12;
inline constexpr int kVbusBits = 8;

// Linear quantisation over [lo, hi] (clamped) to an unsigned code of `bits`
// bits, truncating like the firmware. NaN maps to code 0 (callers never send
// NaN: encodeCommand filters it first).
uint32_t floatToUint(double x, double lo, double hi, int bits);
// Inverse: code * span / (2^bits - 1) + lo.
double uintToFloat(uint32_t code, double lo, double hi, int bits);
// One quantisation step (hi - lo) / (2^bits - 1).
double quantStep(double lo, double hi, int bits);

// Result of encoding a command: bit flags.
enum EncodeFlags : uint8_t {
  kEncodeOk = 0,
  kEncodeClamped = 1,    // at least one field was outside its range and clamped
  kEncodeNonFinite = 2,  // a field was NaN/Inf: the frame commands zero torque (see below)
  kEncodeAvoidedSpecial = 4,  // the packed bits equalled a special frame; kd lowered one step
};

// Motor-space command -> 8-byte frame to `motor_id` (standard ID).
// Safety: if ANY field is NaN or +-Inf the whole command is replaced by
// p = 0 rad, v = 0, kp = 0, kd = 0, tau_ff = 0, i.e. a frame that makes the
// motor produce no torque at all (a clamped Inf position with kp > 0 would
// drive the joint to the end of the range), and kEncodeNonFinite is returned.
uint8_t encodeCommand(const JointCommand& cmd, const ActuatorProtocol& proto, uint8_t motor_id,
                      can::CanFrame& out);

// What a command frame decodes to (used by log decoders and the HIL model).
bool decodeCommand(const can::CanFrame& f, const ActuatorProtocol& proto, JointCommand& out);

// Reply from a motor, motor space.
struct MotorReply {
  uint8_t motor_id = 0;
  double position = 0.0;  // rad
  double velocity = 0.0;  // rad/s
  double torque = 0.0;    // N m (or A on boards that report current; same field range t_min..t_max)
  bool has_vbus = false;  // 7-byte variant
  double vbus = 0.0;      // V
};

enum class DecodeStatus : uint8_t {
  kOk = 0,
  kWrongId,       // not addressed to the master ID (or extended ID)
  kWrongDlc,      // not 6 or 7 data bytes
  kNotData,       // remote or error frame
  kUnknownMotor,  // (bus map) no joint has this bus / motor ID
};
const char* decodeStatusName(DecodeStatus s);

// Reply frame -> motor-space values. The frame's own DLC decides 6/7 bytes.
DecodeStatus decodeReply(const can::CanFrame& f, const ActuatorProtocol& proto, MotorReply& out);
// Motor-side encoder of a reply (HIL model, tests, fuzzing). with_vbus
// selects the 7-byte variant.
void encodeReply(const MotorReply& r, const ActuatorProtocol& proto, bool with_vbus, can::CanFrame& out);

// Special frames: 0xFF x 7 then the mode byte.
enum class SpecialCommand : uint8_t {
  kNone = 0,
  kEnterMotorMode = 0xFC,
  kExitMotorMode = 0xFD,
  kSetZero = 0xFE,
};
void encodeSpecial(SpecialCommand c, uint8_t motor_id, can::CanFrame& out);
// kNone unless the frame is one of the three special frames.
SpecialCommand specialKind(const can::CanFrame& f);
const char* specialName(SpecialCommand c);

}  // namespace omnileap::actuator
