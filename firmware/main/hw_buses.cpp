#include "firmware/main/hw_buses.hpp"

#include <cstdio>
#include <optional>

#include "drivers/can/can_filter.hpp"
#include "drivers/can/socketcan_bus.hpp"
#include "drivers/slcan/slcan_bus.hpp"
#include "omnileap_config.hpp"

namespace omnileap::fwmain {

namespace {
// Static: the buses live as long as the process, never on the heap.
std::optional<can::SocketCanBus> g_sockets[fw::kIoBuses];
std::optional<can::SlcanBus> g_slcans[fw::kIoBuses];
const char* const kSlcanNames[fw::kLogBusNames] = {"slcan0", "slcan1", "slcan2", "slcan3", "slcan4"};
}  // namespace

void openHardwareBuses(const fwrt::Cli& cli, const RobotOptions& o, HwBuses& out) {
  out = HwBuses{};
  for (int b = 0; b < o.can_ifs.size; ++b) {
    can::FilterList filters;
    can::buildBusFilters(b, filters);
    can::SocketCanBus& bus = g_sockets[b].emplace(o.can_ifs.names[b], filters);
    if (bus.open() != can::Status::kOk)
      cli.fail("cannot open CAN interface %s (bus %d): %s", o.can_ifs.names[b], b, bus.lastError());
    out.buses[b] = &bus;
    out.names[b] = o.can_ifs.names[b];
  }
  for (int b = 0; b < o.slcan_devs.size; ++b) {
    can::SlcanBus& bus = g_slcans[b].emplace(o.slcan_devs.names[b]);
    if (bus.open() != can::Status::kOk)
      cli.fail("cannot open SLCAN adapter %s (bus %d): %s", o.slcan_devs.names[b], b, bus.lastError());
    out.buses[b] = &bus;
    out.names[b] = kSlcanNames[b];
  }
  for (int b = 0; b < fw::kIoBuses; ++b)
    if (!out.buses[b])
      std::fprintf(stderr, "%s: warning: no interface for bus %d (%s): its %s will not answer\n", cli.prog(), b,
                   b < config::kNumCanBuses ? "actuators" : "IMU", b < config::kNumCanBuses ? "motors" : "IMU");
}

}  // namespace omnileap::fwmain
