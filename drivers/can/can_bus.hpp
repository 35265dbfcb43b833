// The one CAN bus interface every layer above the buses uses (actuator and
// IMU protocols, firmware, HIL). Implementations: InProcBus (in-process pair,
// drivers/can/inproc_bus.hpp), SocketCanBus (Linux PF_CAN raw socket,
// drivers/can/socketcan_bus.hpp) and SlcanBus (Lawicel ASCII USB-CAN adapter,
// drivers/slcan/slcan_bus.hpp).
//
// Contract (all implementations):
//  - send() never blocks. It returns kOk when the frame went to the
//    driver/kernel/adapter, kQueued when it was kept in the bus's own small tx
//    backlog because the lower layer was full (it goes out, in order, on the
//    next send() or poll()), or a negative status when the frame was dropped.
//  - receive() never blocks: true and one frame, or false when none is ready.
//  - poll(now_ns, deadline_ns) flushes the tx backlog, then waits until a
//    frame is ready or the deadline (absolute, monotonic ns, the caller's
//    clock) has passed. The bus never reads a clock: it waits for
//    deadline_ns - now_ns inside its wait primitive (ppoll), nothing more.
//  - counters() are monotone event counts; state() is the last known bus
//    state; lastError() is a human-readable text naming the interface and
//    the cause of the last failure ("" when none).
// No heap, no exceptions: everything is fixed capacity. The base destructor
// is protected and non-virtual: buses are owned by value, never deleted
// through a CanBus pointer.
#pragma once

#include <cerrno>
#include <cstdint>

#include "drivers/can/can_frame.hpp"

namespace omnileap::can {

// Result of send() and of opening a bus. Modelled on Zephyr's CAN API: the
// negative values are the negated errno codes Zephyr's can_send() returns.
enum class Status : int {
  kOk = 0,
  kQueued = 1,               // accepted into the bus's tx backlog; sent on a later send()/poll()
  kInvalid = -EINVAL,        // frame not valid() (id too wide, dlc > 8) or bad argument
  kNetDown = -ENETDOWN,      // bus not open / interface down / device vanished
  kBusOff = -ENETUNREACH,    // controller is bus-off; frame dropped
  kTxFull = -ENOBUFS,        // lower layer full and backlog full: frame dropped
  kAgain = -EAGAIN,          // nothing could be done now (used by open paths)
  kIo = -EIO,                // any other I/O error (see lastError())
  kNoDevice = -ENODEV,       // no such interface / tty
  kNotSupported = -EAFNOSUPPORT,  // kernel has no SocketCAN
};

inline bool accepted(Status s) { return s == Status::kOk || s == Status::kQueued; }

inline const char* statusName(Status s) {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kQueued: return "queued";
    case Status::kInvalid: return "invalid frame/argument (-EINVAL)";
    case Status::kNetDown: return "bus down (-ENETDOWN)";
    case Status::kBusOff: return "bus-off (-ENETUNREACH)";
    case Status::kTxFull: return "tx queue full (-ENOBUFS)";
    case Status::kAgain: return "try again (-EAGAIN)";
    case Status::kIo: return "I/O error (-EIO)";
    case Status::kNoDevice: return "no such device (-ENODEV)";
    case Status::kNotSupported: return "no SocketCAN in this kernel (-EAFNOSUPPORT)";
  }
  return "unknown status";
}

enum class PollResult : uint8_t {
  kReady,    // at least one frame can be received now
  kTimeout,  // deadline reached, nothing received
  kDown,     // bus is not usable (not open, interface gone, device vanished)
};

// Error state of the CAN controller (ISO 11898 fault confinement), as far as
// the bus can tell. kStopped = not open or device gone.
enum class BusState : uint8_t { kStopped, kActive, kWarning, kPassive, kBusOff };

inline const char* busStateName(BusState s) {
  switch (s) {
    case BusState::kStopped: return "stopped";
    case BusState::kActive: return "error-active";
    case BusState::kWarning: return "error-warning";
    case BusState::kPassive: return "error-passive";
    case BusState::kBusOff: return "bus-off";
  }
  return "?";
}

// Per-bus event counters; all monotone.
struct BusCounters {
  uint64_t frames_in = 0;       // data/remote frames handed to receive()
  uint64_t frames_out = 0;      // frames handed to the kernel/adapter/peer
  uint64_t dropped = 0;         // received frames lost: rx queue full, kernel socket overflow, adapter overrun
  uint64_t malformed = 0;       // unparseable input (bad SLCAN line, short socket read, invalid frame)
  uint64_t tx_queue_full = 0;   // times the lower layer refused a frame (ENOBUFS/EAGAIN, peer queue full)
  uint64_t tx_dropped = 0;      // frames send() dropped (backlog full, bus-off, down)
  uint64_t error_frames = 0;    // error frames / error indications seen (SocketCAN CAN_ERR_FLAG, SLCAN \a, F flags)
  uint64_t bus_off_events = 0;  // transitions into bus-off
  uint64_t restarts = 0;        // controller restarts after bus-off (CAN_ERR_RESTARTED)
  uint64_t io_errors = 0;       // failed system calls other than back-pressure
};

class CanBus {
 public:
  // Non-blocking send; see the contract above.
  virtual Status send(const CanFrame& frame) = 0;
  // Non-blocking receive of one frame.
  virtual bool receive(CanFrame& frame) = 0;
  // Flush tx backlog, then wait until a frame is ready or deadline_ns (same
  // clock as now_ns) has passed. deadline_ns <= now_ns: check without waiting.
  virtual PollResult poll(int64_t now_ns, int64_t deadline_ns) = 0;
  // Interface or device name ("can0", "/dev/ttyACM0", "inproc:a").
  virtual const char* name() const = 0;

  const BusCounters& counters() const { return counters_; }
  BusState state() const { return state_; }
  // Text of the last failure ("" when none), names the interface and the cause.
  const char* lastError() const { return last_error_; }

  CanBus(const CanBus&) = delete;
  CanBus& operator=(const CanBus&) = delete;

 protected:
  CanBus() { last_error_[0] = '\0'; }
  ~CanBus() = default;

  // printf-style, truncated to the buffer.
  void setError(const char* fmt, ...) __attribute__((format(printf, 2, 3)));
  void clearError() { last_error_[0] = '\0'; }
  // Applies a new controller state, counting bus-off transitions.
  void setState(BusState s) {
    if (s == BusState::kBusOff && state_ != BusState::kBusOff) ++counters_.bus_off_events;
    state_ = s;
  }

  BusCounters counters_;
  BusState state_ = BusState::kStopped;
  char last_error_[256];
};

// Nanoseconds from now_ns to deadline_ns as a ppoll timeout (never negative).
// Shared by the buses so every wait computes its timeout the same way.
struct WaitTime {
  int64_t sec;
  int64_t nsec;
};
inline WaitTime waitTime(int64_t now_ns, int64_t deadline_ns) {
  const int64_t d = deadline_ns > now_ns ? deadline_ns - now_ns : 0;
  return {d / 1000000000LL, d % 1000000000LL};
}

// Waits until fd is readable or the time in `remaining` has passed, in the
// kernel's ppoll, which (unlike glibc's wrapper) writes the time left back
// into `remaining`; so a caller can wait again for the rest of the same
// deadline without reading a clock. Retries on EINTR. Returns the revents
// (0 on timeout), or -errno on failure.
int waitReadable(int fd, WaitTime& remaining);

// "EAFNOSUPPORT", "ENODEV", ... for the codes the buses report; "errno N" otherwise
// (thread-unsafe static buffer only for unknown codes).
const char* errnoName(int e);

}  // namespace omnileap::can
