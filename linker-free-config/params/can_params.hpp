// Parameters of the can module (types and Mini Cheetah defaults), in
// namespace omnileap::config. Owned by that module; see module_params.hpp.
#pragma once

#include "linker-free-config/params/config_types.hpp"

namespace omnileap::config {

// IMU on CAN (drivers/imu/, message table in drivers/imu/README.md): three
// standard-ID frames per sample, each carrying the same 8-bit sequence.
struct ImuCanParams {
  int bus;                 // bus index the IMU publishes on
  unsigned quat_id;        // orientation quaternion w,x,y,z: 4 x int14 + seq
  unsigned gyro_id;        // angular rate: 3 x int16 + seq
  unsigned accel_id;       // specific force: 3 x int16 + seq
  double gyro_range;       // rad/s at int16 +-32767
  double accel_range;      // m/s^2 at int16 +-32767
};
// +-2000 deg/s and +-16 g full scale (common MEMS IMU ranges); IDs above the
// motor IDs and the master ID so they never collide with actuator traffic.
// Bus 4 = a fifth, IMU-only bus: three frames per 1 ms sample (~330 bits)
// do not fit on a motor bus that is already 62-75 % loaded at 1 Mbit/s.
constexpr ImuCanParams makeImuCan() {
  ImuCanParams p{};
  p.bus = 4;
  p.quat_id = 0x100u;
  p.gyro_id = 0x101u;
  p.accel_id = 0x102u;
  p.gyro_range = 34.906585039886590;  // 2000 deg/s
  p.accel_range = 156.90640;          // 16 g
  return p;
}
inline constexpr ImuCanParams kImuCan = makeImuCan();

// IMU plausibility: a sample beyond any of these is a fault. The ONE source
// for both users: the controller's input guard (control/jump/input_guard,
// -> SAFE) and the firmware supervisor (firmware/safety, -> safe state).
struct ImuLimitParams {
  double max_gyro;             // rad/s, any axis
  double max_accel;            // m/s^2, any axis
  double max_quat_norm_error;  // | |q| - 1 |
  // An accelerometer reading beyond max_accel is a fault only when this many
  // consecutive samples are beyond it (1 = at once). The others (non-finite,
  // quaternion, gyro) are faults at once.
  int accel_over_samples;
};
// Inside the wire's full scale (kImuCan: 34.9 rad/s, 156.9 m/s^2), so a
// decoded sample can reach them. 150 m/s^2 is the accelerometer's own
// saturation, not an implausible body motion: the Mini Cheetah's VectorNav
// VN-100 measures +-16 g (156.9 m/s^2, the VN-100 datasheet's accelerometer
// range; the wire's full scale above is the same). A foot striking stiff
// ground decelerates the trunk past that for a sample or two (randomised
// sweeps of the built-in model, 2 x 500 jumps, ground stiffness up to
// 5e5 N/m: 10 jumps had samples over 150 m/s^2 at touchdown, in runs of 1-2
// samples), and a clipped sample costs the velocity estimate at most
// (a - 150 m/s^2) x 1 ms. A stuck or saturated accelerometer stays there:
// 10 consecutive samples (10 ms, longer than a touchdown impact, shorter
// than the 25 ms motor CAN timeout) make it a fault.
constexpr ImuLimitParams makeImuLimits() {
  ImuLimitParams p{};
  p.max_gyro = 30.0;
  p.max_accel = 150.0;
  p.max_quat_norm_error = 0.1;
  p.accel_over_samples = 10;
  return p;
}
inline constexpr ImuLimitParams kImuLimits = makeImuLimits();
static_assert(kImuLimits.max_gyro < kImuCan.gyro_range && kImuLimits.max_accel < kImuCan.accel_range,
              "IMU limits beyond the wire's range could never trip on a decoded sample");

// CAN buses (drivers/can/, drivers/slcan/; see drivers/can/README.md).
struct CanBusParams {
  bool deliver_error_frames;    // hand error frames to receive() (else only counted and decoded into state())
  bool socketcan_loopback;      // CAN_RAW_LOOPBACK: other sockets on this host see our frames
  int socketcan_rcvbuf;         // SO_RCVBUF bytes, 0 = kernel default
  int slcan_bitrate_code;       // S0..S8; S8 = 1 Mbit/s (the actuator buses)
  int slcan_answer_timeout_ms;  // wait per command when opening (CANable firmware never answers)
  bool slcan_timestamps;        // send Z1 (adapter ms stamps on received frames)
  unsigned slcan_uart_baud;     // termios speed; USB CDC adapters ignore it
};
constexpr CanBusParams makeCanBus() {
  CanBusParams p{};
  p.deliver_error_frames = false;
  p.socketcan_loopback = true;
  p.socketcan_rcvbuf = 0;
  p.slcan_bitrate_code = 8;
  p.slcan_answer_timeout_ms = 50;
  p.slcan_timestamps = false;
  p.slcan_uart_baud = 115200u;
  return p;
}
inline constexpr CanBusParams kCanBus = makeCanBus();

}  // namespace omnileap::config
