// SocketCAN bus: a PF_CAN / SOCK_RAW / CAN_RAW socket bound to one interface
// by name (can0, vcan0, slcan0, a gs_usb adapter's canN, ...).
//
//  - open() (at start, before the loop; no heap): socket, SIOCGIFINDEX,
//    interface-up check, CAN_RAW_FILTER from the FilterList given to the
//    constructor, CAN_RAW_ERR_FILTER, CAN_RAW_LOOPBACK, SO_TIMESTAMPNS
//    (kernel receive time, CLOCK_REALTIME ns like candump), SO_RXQ_OVFL
//    (kernel drop counter -> counters().dropped), optional SO_RCVBUF, bind.
//    Failures return a Status and lastError() names the interface and the
//    cause, e.g. "vcan0: socket(PF_CAN, SOCK_RAW, CAN_RAW) failed:
//    EAFNOSUPPORT (...): this kernel has no SocketCAN ...".
//  - receive()/poll() read in batches with recvmmsg(MSG_DONTWAIT), only as
//    many frames as the rx queue has room for (the rest waits in the kernel).
//  - Error frames are decoded (can_error.hpp) into state() and the counters;
//    they reach receive() only when options.deliver_error_frames is set.
//  - send() never blocks: ENOBUFS/EAGAIN (qdisc full, txqueuelen 10 by
//    default) counts tx_queue_full and keeps the frame in a small backlog
//    sent, in order, on the next send()/poll(); a full backlog drops the
//    frame (kTxFull); while bus-off a refused frame is dropped (kBusOff).
#pragma once

#include <cstddef>
#include <cstdint>

#include "drivers/can/can_bus.hpp"
#include "drivers/can/can_error.hpp"
#include "drivers/can/can_filter.hpp"
#include "drivers/can/spsc_queue.hpp"
#include "omnileap_config.hpp"

namespace omnileap::can {

struct SocketCanOptions {
  bool deliver_error_frames = config::kCanBus.deliver_error_frames;
  bool loopback = config::kCanBus.socketcan_loopback;  // other local sockets see our frames
  bool recv_own_msgs = false;                          // this socket sees its own frames
  int rcvbuf = config::kCanBus.socketcan_rcvbuf;       // 0 = kernel default
  uint32_t err_mask = err::kErrMask;                   // error classes to receive
};

inline constexpr size_t kSocketCanRxQueue = 64;
inline constexpr size_t kSocketCanTxBacklog = 16;
inline constexpr size_t kSocketCanRxBatch = 16;

class SocketCanBus final : public CanBus {
 public:
  // Stores the configuration only; open() does the work.
  SocketCanBus(const char* ifname, const FilterList& filters, const SocketCanOptions& options = {});
  ~SocketCanBus();

  Status open();
  void close();
  bool isOpen() const { return fd_ >= 0; }
  int fd() const { return fd_; }

  Status send(const CanFrame& frame) override;
  bool receive(CanFrame& frame) override;
  PollResult poll(int64_t now_ns, int64_t deadline_ns) override;
  const char* name() const override { return ifname_; }

  size_t txBacklog() const { return backlog_.size(); }
  // The most recent error frame, decoded.
  const ErrorInfo& lastErrorFrame() const { return last_error_frame_; }

 private:
  enum class WriteResult { kOk, kFull, kDown, kFailed };
  WriteResult writeFrame(const CanFrame& f);
  void flushBacklog();
  // Reads what is queued in the kernel (up to the rx queue's free room);
  // returns false when the socket failed (bus marked down).
  bool readBatch();
  void handleError(const CanFrame& f);
  void failRead(int e);

  char ifname_[20];
  FilterList filters_;
  SocketCanOptions options_;
  int fd_ = -1;
  uint32_t kernel_drops_ = 0;  // last SO_RXQ_OVFL value
  ErrorInfo last_error_frame_;
  SpscQueue<CanFrame, kSocketCanRxQueue> rx_;
  SpscQueue<CanFrame, kSocketCanTxBacklog> backlog_;
};

}  // namespace omnileap::can
