// The buses allocate nothing: global operator new is replaced by a counting
// one, and thousands of ticks of in-process traffic, filter matching and
// error-frame decoding must not move the counter.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "drivers/can/can_error.hpp"
#include "drivers/can/can_filter.hpp"
#include "drivers/can/inproc_bus.hpp"

#include "tests/counting_allocator/counting_allocator.hpp"

using namespace omnileap::can;

TEST(NoHeap, InProcTicksFiltersAndErrorDecodingDoNotAllocate) {
  InProcLink link("heap");
  FilterList motor;
  ASSERT_TRUE(buildBusFilters(0, motor));
  CanFrame cmd;
  cmd.id = 1;
  cmd.dlc = 8;
  CanFrame err;
  err.error = true;
  err.id = err::kCrtl | err::kBusOff;
  err.dlc = 8;
  char text[96];
  long sent = 0, got = 0, passed = 0;
  const long before = g_allocs.load();
  for (int tick = 0; tick < 5000; ++tick) {
    for (int k = 0; k < 12; ++k) {
      cmd.data[0] = uint8_t(k);
      sent += link.a().send(cmd) == Status::kOk;
    }
    link.b().poll(tick, tick);
    CanFrame g;
    while (link.b().receive(g)) {
      ++got;
      passed += motor.matches(g);
    }
    const ErrorInfo e = decodeErrorFrame(err);
    describeError(e, text, sizeof(text));
  }
  const long after = g_allocs.load();
  EXPECT_EQ(after - before, 0);
  EXPECT_EQ(sent, 5000 * 12);
  EXPECT_EQ(got, sent);
  EXPECT_EQ(passed, 0);  // id 1 commands are not motor replies
}
