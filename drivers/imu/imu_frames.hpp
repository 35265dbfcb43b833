// IMU samples on CAN: three standard-ID frames per sample (quaternion, gyro,
// accel), each with the same 8-bit sequence number; message table in
// drivers/imu/README.md, IDs and scales in config::ImuCanParams. The HIL
// model publishes with encodeImu(), the firmware assembles with
// ImuAssembler. Pure, no heap.
#pragma once

#include <cstdint>

#include "linker-free-config/params/can_params.hpp"
#include "interface/robot_io.hpp"
#include "drivers/can/can_frame.hpp"

namespace omnileap::imu {

using config::ImuCanParams;

inline constexpr int kQuatBits = 14;                   // signed, per component
inline constexpr double kQuatScale = 8191.0;           // code = round(c * 8191), |c| <= 1
inline constexpr double kInt16Scale = 32767.0;         // code = round(x / range * 32767)

enum class ImuFrameKind : uint8_t { kNone = 0, kQuat, kGyro, kAccel };
const char* imuFrameKindName(ImuFrameKind k);

// Quantisation helpers (round to nearest, clamp to the code range; NaN -> 0).
int32_t quantiseSigned(double x, double full_scale, int32_t max_code);

// One sample -> frames[0] quaternion, [1] gyro, [2] accel; the low 8 bits of
// sample.sequence go on the wire. The quaternion is normalised and sent
// with w >= 0 (q and -q are the same rotation). Returns false (and writes
// an identity/zero sample with the same sequence) if the sample has a
// non-finite value.
bool encodeImu(const ImuSample& s, const ImuCanParams& p, can::CanFrame (&frames)[3]);

// What one frame carries.
struct ImuFramePayload {
  ImuFrameKind kind = ImuFrameKind::kNone;
  uint8_t sequence = 0;
  double v[4] = {0, 0, 0, 0};  // quat w,x,y,z (not yet normalised) or x,y,z
};

enum class ImuDecodeStatus : uint8_t {
  kOk = 0,
  kNotImu,    // another ID, extended, remote or error frame
  kWrongDlc,  // an IMU ID with the wrong length
  kBadQuat,   // quaternion of (near) zero norm
};
const char* imuDecodeStatusName(ImuDecodeStatus s);

ImuDecodeStatus decodeImuFrame(const can::CanFrame& f, const ImuCanParams& p, ImuFramePayload& out);

// Collects the three frames of one sequence number, in any order, and emits
// a full ImuSample once all three have arrived. A frame of a different
// sequence abandons the incomplete one (counted in incomplete()). The 8-bit
// wire sequence is unwrapped into ImuSample::sequence (32 bit) relative to
// the previous emitted sample, so a wrap 255 -> 0 continues 256, 257, ...
class ImuAssembler {
 public:
  explicit ImuAssembler(const ImuCanParams& p) : p_(p) {}

  enum class Result : uint8_t { kNone = 0, kSample, kIgnored, kMalformed };
  // Feed a frame; kSample when `out` holds a new complete sample.
  Result push(const can::CanFrame& f, ImuSample& out);

  uint32_t samples() const { return samples_; }
  uint32_t incomplete() const { return incomplete_; }
  uint32_t malformed() const { return malformed_; }
  uint32_t duplicates() const { return duplicates_; }

 private:
  ImuCanParams p_;
  bool pending_ = false;
  uint8_t pending_seq_ = 0;
  uint8_t have_ = 0;  // bit 0 quat, 1 gyro, 2 accel
  double quat_[4] = {1, 0, 0, 0};
  double gyro_[3] = {0, 0, 0};
  double accel_[3] = {0, 0, 0};
  bool started_ = false;
  uint8_t last_seq8_ = 0;
  uint32_t last_seq_ = 0;
  uint32_t samples_ = 0, incomplete_ = 0, malformed_ = 0, duplicates_ = 0;
};

}  // namespace omnileap::imu
