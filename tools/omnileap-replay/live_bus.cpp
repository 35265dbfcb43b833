#include "live_bus.hpp"

#include <signal.h>

#include <atomic>
#include <cstdio>

#include "drivers/can/can_filter.hpp"

namespace replay {

using namespace omnileap;

namespace {
std::atomic<bool> g_stop{false};
void onStopSignal(int) { g_stop.store(true); }
}  // namespace

can::SocketCanBus* openSocketCan(const char* prog, const std::string& name, int bus,
                                 std::vector<std::unique_ptr<can::SocketCanBus>>& owned) {
  auto s = std::make_unique<can::SocketCanBus>(name.c_str(), can::FilterList::all());
  if (s->open() != can::Status::kOk) {
    std::fprintf(stderr, "%s: cannot open %s (bus %d): %s\n", prog, name.c_str(), bus, s->lastError());
    return nullptr;
  }
  owned.push_back(std::move(s));
  return owned.back().get();
}

void stopOnSignals() {
  signal(SIGINT, onStopSignal);
  signal(SIGTERM, onStopSignal);
}

bool stopRequested() { return g_stop.load(); }

}  // namespace replay
