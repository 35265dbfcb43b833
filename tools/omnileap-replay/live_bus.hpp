// What the two live replay modes (bus: the recording onto a bus; robot: the
// recording answering a firmware) share: SocketCAN interfaces opened by
// name, and a stop flag that SIGINT/SIGTERM set so a run ends with its
// summary.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "drivers/can/socketcan_bus.hpp"

namespace replay {

// Opens interface `name` for bus `bus` with every frame let through; the
// bus is kept in `owned`. nullptr after a one-line message on stderr.
omnileap::can::SocketCanBus* openSocketCan(const char* prog, const std::string& name, int bus,
                                           std::vector<std::unique_ptr<omnileap::can::SocketCanBus>>& owned);

// From the call on, SIGINT and SIGTERM set the flag stopRequested() reads.
void stopOnSignals();
bool stopRequested();

}  // namespace replay
