// SlcanBus and the codec allocate nothing after open: global operator new
// is replaced by a counting one around a few hundred frames through the pty.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <thread>

#include "drivers/slcan/slcan_bus.hpp"
#include "hil/emulator/slcan_adapter_emulator.hpp"

#include "tests/counting_allocator/counting_allocator.hpp"

using namespace omnileap;
using namespace omnileap::can;

TEST(NoHeap, SlcanTrafficDoesNotAllocate) {
  hil::SlcanAdapterEmulator emu;
  ASSERT_TRUE(emu.start());
  SlcanBus bus(emu.slavePath());
  std::atomic<bool> stop{false};
  std::thread t([&] {
    while (!stop.load()) {
      emu.pump();
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });
  const Status s = bus.open();
  stop = true;
  t.join();
  ASSERT_EQ(s, Status::kOk) << bus.lastError();
  CanFrame f;
  f.id = 0;
  f.dlc = 6;
  long sent = 0, got = 0;
  const long before = g_allocs.load();
  for (int tick = 0; tick < 300; ++tick) {
    f.data[0] = uint8_t(tick);
    sent += accepted(bus.send(f));
    emu.canSend(f);
    emu.pump();
    bus.poll(0, 1000000);
    CanFrame g;
    while (bus.receive(g)) ++got;
    while (emu.canReceive(g)) {
    }
  }
  const long after = g_allocs.load();
  EXPECT_EQ(after - before, 0);
  EXPECT_EQ(sent, 300);
  // The rest (the pty hands data over asynchronously) after the measurement.
  for (int i = 0; i < 100 && got < 300; ++i) {
    if (bus.poll(0, 1'000'000'000) != PollResult::kReady) continue;
    CanFrame g;
    while (bus.receive(g)) ++got;
  }
  EXPECT_EQ(got, 300);
  EXPECT_EQ(bus.counters().malformed, 0u);
}
