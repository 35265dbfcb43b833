// What the control loop hands to the non-real-time logger: CAN frames (for a
// candump-format log) and one state row per tick (for the CSV), each through
// a fixed-capacity lock-free SPSC ring. The loop only ever push()es; a full
// ring drops the record and counts it, so the loop never waits for the disk.
#pragma once

#include <atomic>
#include <cstdint>

#include "interface/robot_io.hpp"
#include "drivers/can/can_frame.hpp"
#include "drivers/can/spsc_queue.hpp"

namespace omnileap::fw {

struct LoggedFrame {
  int64_t t_ns = 0;     // firmware time (monotonic ns) of the receive / send
  int16_t bus = 0;
  char dir = 'R';       // 'R' received, 'T' sent
  can::CanFrame frame;
};

struct StateRow {
  int64_t tick = 0;
  double t = 0.0;          // s, controller time
  int32_t phase = 0;       // jump::Phase
  uint32_t faults = 0;     // SafetySupervisor causes (0 = none)
  int32_t safe = 0;
  int32_t jumps = 0;
  double p_est[3], v_est[3], p_ref[3];
  double q[kNumJoints], qd[kNumJoints], tau[kNumJoints], tau_ff[kNumJoints];
};

inline constexpr int kLogBusNames = 5;  // 4 actuator buses + the IMU bus
inline constexpr size_t kFrameRingCapacity = 1u << 14;  // 16384 frames = ~0.6 s of traffic
inline constexpr size_t kRowRingCapacity = 1u << 11;    // 2048 rows = 2 s

struct LogRings {
  can::SpscQueue<LoggedFrame, kFrameRingCapacity> frames;
  can::SpscQueue<StateRow, kRowRingCapacity> rows;
  std::atomic<uint64_t> frames_dropped{0};
  std::atomic<uint64_t> rows_dropped{0};

  void pushFrame(const LoggedFrame& f) {
    if (!frames.push(f)) frames_dropped.fetch_add(1, std::memory_order_relaxed);
  }
  void pushRow(const StateRow& r) {
    if (!rows.push(r)) rows_dropped.fetch_add(1, std::memory_order_relaxed);
  }
};

}  // namespace omnileap::fw
