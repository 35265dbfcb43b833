// Parameters of the can module (types and Mini Cheetah defaults), in
// namespace omnileap::config. Owned by that module; see module_params.hpp.
#pragma once

#include "common/config_types.hpp"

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
inline constexpr ImuCanParams kImuCan{4, 0x100u, 0x101u, 0x102u, 34.906585039886590, 156.90640};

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
inline constexpr CanBusParams kCanBus{false, true, 0, 8, 50, false, 115200u};

}  // namespace omnileap::config
