// In-process CAN bus: a link of two fixed-capacity queues, one per direction,
// whose two ends are CanBus objects. For tests, and for running the firmware
// and the robot model in one process (one thread each end, or one thread for
// both). Each direction is a single-producer single-consumer queue; poll()
// sleeps in ppoll on an eventfd that the other end signals only when this
// end is waiting, so the common single-threaded send/receive path makes no
// system call.
//
// Errors: an invalid frame -> kInvalid (tx_dropped); the peer's queue full ->
// kTxFull (tx_queue_full and tx_dropped; there is no backlog: the queue is
// the buffer); an end set down with setDown(true) -> kNetDown / PollResult::kDown.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "drivers/can/can_bus.hpp"
#include "drivers/can/spsc_queue.hpp"

namespace omnileap::can {

// Frames each direction can hold: 4 ticks of 12 actuator + 3 IMU frames.
inline constexpr size_t kInProcQueueCapacity = 64;

class InProcLink;

class InProcBus final : public CanBus {
 public:
  Status send(const CanFrame& frame) override;
  bool receive(CanFrame& frame) override;
  PollResult poll(int64_t now_ns, int64_t deadline_ns) override;
  const char* name() const override { return name_; }

  // Simulates a vanished interface: sends fail with kNetDown, poll reports kDown.
  void setDown(bool down);
  // Frames waiting for this end.
  size_t pending() const;

 private:
  friend class InProcLink;
  InProcBus() = default;
  ~InProcBus() = default;

  InProcLink* link_ = nullptr;
  int side_ = 0;
  char name_[40] = {0};
};

class InProcLink {
 public:
  // name: prefix of the two ends' names ("<name>:a", "<name>:b").
  explicit InProcLink(const char* name = "inproc");
  ~InProcLink();
  InProcLink(const InProcLink&) = delete;
  InProcLink& operator=(const InProcLink&) = delete;

  InProcBus& a() { return end_[0]; }
  InProcBus& b() { return end_[1]; }
  // False when the eventfds could not be created: poll() then never sleeps
  // (it returns kTimeout at once when nothing is queued).
  bool canWait() const { return efd_[0] >= 0 && efd_[1] >= 0; }

 private:
  friend class InProcBus;
  SpscQueue<CanFrame, kInProcQueueCapacity> to_[2];  // to_[i]: frames towards end i
  int efd_[2] = {-1, -1};                            // efd_[i]: wakes end i
  std::atomic<bool> waiting_[2];                     // end i is inside poll()
  std::atomic<bool> down_[2];
  InProcBus end_[2];
};

}  // namespace omnileap::can
