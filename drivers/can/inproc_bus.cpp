#include "drivers/can/inproc_bus.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>

namespace omnileap::can {

InProcLink::InProcLink(const char* name) {
  for (int i = 0; i < 2; ++i) {
    waiting_[i].store(false);
    down_[i].store(false);
    efd_[i] = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    end_[i].link_ = this;
    end_[i].side_ = i;
    std::snprintf(end_[i].name_, sizeof(end_[i].name_), "%s:%c", name ? name : "inproc", i == 0 ? 'a' : 'b');
    end_[i].state_ = BusState::kActive;
  }
}

InProcLink::~InProcLink() {
  for (int fd : efd_)
    if (fd >= 0) ::close(fd);
}

void InProcBus::setDown(bool down) {
  link_->down_[side_].store(down);
  state_ = down ? BusState::kStopped : BusState::kActive;
  if (down) setError("%s: set down", name_);
  else clearError();
}

size_t InProcBus::pending() const { return link_->to_[side_].size(); }

Status InProcBus::send(const CanFrame& frame) {
  if (link_->down_[side_].load(std::memory_order_relaxed)) {
    ++counters_.tx_dropped;
    return Status::kNetDown;
  }
  if (!frame.valid()) {
    ++counters_.tx_dropped;
    return Status::kInvalid;
  }
  const int peer = 1 - side_;
  if (!link_->to_[peer].push(frame)) {
    ++counters_.tx_queue_full;
    ++counters_.tx_dropped;
    return Status::kTxFull;
  }
  ++counters_.frames_out;
  // Pairs with the fence in poll(): either the peer sees the frame before it
  // sleeps, or we see its waiting flag and wake it.
  std::atomic_thread_fence(std::memory_order_seq_cst);
  if (link_->waiting_[peer].load(std::memory_order_relaxed) && link_->efd_[peer] >= 0) {
    const uint64_t one = 1;
    if (::write(link_->efd_[peer], &one, sizeof(one)) < 0) ++counters_.io_errors;
  }
  return Status::kOk;
}

bool InProcBus::receive(CanFrame& frame) {
  if (link_->down_[side_].load(std::memory_order_relaxed)) return false;
  if (!link_->to_[side_].pop(frame)) return false;
  ++counters_.frames_in;
  return true;
}

PollResult InProcBus::poll(int64_t now_ns, int64_t deadline_ns) {
  if (link_->down_[side_].load(std::memory_order_relaxed)) return PollResult::kDown;
  auto& q = link_->to_[side_];
  if (!q.empty()) return PollResult::kReady;
  if (deadline_ns <= now_ns || link_->efd_[side_] < 0) return PollResult::kTimeout;

  link_->waiting_[side_].store(true, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_seq_cst);
  // Clear stale wake-ups before sleeping: a sender that signals after this
  // read has pushed a frame, which the check below or the wake-up sees.
  uint64_t drain;
  if (::read(link_->efd_[side_], &drain, sizeof(drain)) < 0 && errno != EAGAIN) ++counters_.io_errors;
  PollResult r = PollResult::kTimeout;
  if (!q.empty()) {
    r = PollResult::kReady;
  } else {
    const WaitTime w = waitTime(now_ns, deadline_ns);
    timespec ts{static_cast<time_t>(w.sec), static_cast<long>(w.nsec)};
    pollfd p{link_->efd_[side_], POLLIN, 0};
    const int n = ::ppoll(&p, 1, &ts, nullptr);
    if (n < 0 && errno != EINTR) ++counters_.io_errors;
    if (!q.empty()) r = PollResult::kReady;
  }
  link_->waiting_[side_].store(false, std::memory_order_relaxed);
  return r;
}

}  // namespace omnileap::can
