// The host side of omnileap-fw-sim's timing report: the --stress busy
// thread for the other core, and what the machine took from the control
// thread (steal/irq time of its CPU). The control thread's real-time set-up
// itself is the firmware's (firmware/runtime/rt_env.hpp).
#pragma once

#include <atomic>

namespace omnileap::fwsim {

// Steal + irq + softirq time (ms) of one CPU from /proc/stat (-1: unreadable).
// Steal is time the hypervisor ran something else while this vCPU wanted to run.
struct CpuLost {
  double steal_ms = -1, irq_ms = -1;
};
CpuLost cpuLost(int cpu);

// The --stress load on `cpu` until *stop; *ran_on = the core it ran on.
void busyLoop(std::atomic<bool>* stop, int cpu, std::atomic<int>* ran_on);

}  // namespace omnileap::fwsim
