// Whether this machine's PMU counts instructions for a user thread
// (perf_event_open of PERF_COUNT_HW_INSTRUCTIONS, user space only). Most
// hypervisors hide the PMU from their guests; then the timing check has only
// the profiled (callgrind) instruction counts and says so.
#pragma once

#include <cstdint>

namespace omnileap::hil::timing {

struct PmuStatus {
  bool available = false;
  char reason[160] = "";  // why not, e.g. "perf_event_open(instructions): No such file or directory"
};

// Opens and closes a counter on the calling thread.
PmuStatus probePmu();

// An instruction counter of the calling thread (user space), read with
// read(2). No-op (open() false) without a PMU.
class InstructionCounter {
 public:
  InstructionCounter() = default;
  ~InstructionCounter();
  InstructionCounter(const InstructionCounter&) = delete;
  InstructionCounter& operator=(const InstructionCounter&) = delete;
  bool open();
  bool isOpen() const { return fd_ >= 0; }
  // Instructions retired since open(); -1 when not open or the read failed.
  int64_t read() const;

 private:
  int fd_ = -1;
};

}  // namespace omnileap::hil::timing
