// SocketCAN bus. On a host without SocketCAN (this one: socket(PF_CAN) ->
// EAFNOSUPPORT) the open error is checked and the real-socket tests skip;
// in the VM (tests/vm) with vcan0 up they run a two-socket loopback.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "drivers/can/socketcan_bus.hpp"

using namespace omnileap::can;

namespace {

// errno of socket(PF_CAN, SOCK_RAW, CAN_RAW), 0 when it works.
int pfCanErrno() {
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) return errno;
  ::close(fd);
  return 0;
}

bool contains(const char* hay, const char* needle) { return std::string(hay).find(needle) != std::string::npos; }

#define SKIP_WITHOUT_SOCKETCAN()                                                              \
  do {                                                                                        \
    if (pfCanErrno() != 0)                                                                    \
      GTEST_SKIP() << "kernel has no SocketCAN; the vcan tests run in the VM (tests/vm)"; \
  } while (0)

// vcan0 must exist and be up in the VM; skip with the recipe otherwise.
#define SKIP_WITHOUT_VCAN0(bus)                                                                       \
  do {                                                                                                \
    const Status s_ = (bus).open();                                                                   \
    if (s_ == Status::kNoDevice || s_ == Status::kNetDown)                                            \
      GTEST_SKIP() << "no vcan0 up (" << (bus).lastError()                                            \
                   << "); ip link add dev vcan0 type vcan && ip link set up vcan0";                  \
    ASSERT_EQ(s_, Status::kOk) << (bus).lastError();                                                  \
  } while (0)

CanFrame frame(uint32_t id, uint8_t dlc, bool ext = false) {
  CanFrame f;
  f.id = id;
  f.dlc = dlc;
  f.extended = ext;
  for (uint8_t i = 0; i < dlc; ++i) f.data[i] = uint8_t(0xA0 + i);
  return f;
}

}  // namespace

TEST(SocketCan, OpenWithoutSocketCanNamesInterfaceAndCause) {
  const int e = pfCanErrno();
  if (e == 0) GTEST_SKIP() << "this kernel has SocketCAN; the EAFNOSUPPORT path cannot be provoked here";
  ASSERT_EQ(e, EAFNOSUPPORT) << "unexpected socket(PF_CAN) errno " << e;
  SocketCanBus bus("vcan0", FilterList::all());
  EXPECT_EQ(bus.open(), Status::kNotSupported);
  EXPECT_FALSE(bus.isOpen());
  EXPECT_TRUE(contains(bus.lastError(), "vcan0")) << bus.lastError();
  EXPECT_TRUE(contains(bus.lastError(), "EAFNOSUPPORT")) << bus.lastError();
  EXPECT_TRUE(contains(bus.lastError(), "no SocketCAN")) << bus.lastError();
  // The closed bus refuses traffic cleanly.
  EXPECT_EQ(bus.send(frame(1, 1)), Status::kNetDown);
  EXPECT_EQ(bus.poll(0, 1000000), PollResult::kDown);
  CanFrame g;
  EXPECT_FALSE(bus.receive(g));
  EXPECT_EQ(bus.counters().tx_dropped, 1u);
  EXPECT_EQ(bus.state(), BusState::kStopped);
}

TEST(SocketCan, BadInterfaceNameIsRejectedBeforeAnySocket) {
  SocketCanBus empty("", FilterList::all());
  EXPECT_EQ(empty.open(), Status::kInvalid);
  SocketCanBus longname("a_name_longer_than_15", FilterList::all());
  EXPECT_EQ(longname.open(), Status::kInvalid);
  EXPECT_TRUE(contains(longname.lastError(), "bad CAN interface name")) << longname.lastError();
}

TEST(SocketCan, MissingInterfaceNamesIt) {
  SKIP_WITHOUT_SOCKETCAN();
  SocketCanBus bus("nosuchcan9", FilterList::all());
  EXPECT_EQ(bus.open(), Status::kNoDevice);
  EXPECT_TRUE(contains(bus.lastError(), "nosuchcan9")) << bus.lastError();
  EXPECT_TRUE(contains(bus.lastError(), "ENODEV")) << bus.lastError();
}

TEST(SocketCan, VcanLoopbackBetweenTwoSockets) {
  SKIP_WITHOUT_SOCKETCAN();
  SocketCanBus tx("vcan0", FilterList{});  // tx-only: receives no data frames
  SocketCanBus rx("vcan0", FilterList::all());
  SKIP_WITHOUT_VCAN0(tx);
  ASSERT_EQ(rx.open(), Status::kOk) << rx.lastError();
  const CanFrame sent[] = {frame(0x000, 6), frame(0x7FF, 8), frame(0x1ABCDEF0, 0, true), frame(0x123, 3)};
  for (const CanFrame& f : sent) ASSERT_TRUE(accepted(tx.send(f))) << tx.lastError();
  for (const CanFrame& f : sent) {
    ASSERT_EQ(rx.poll(0, 1'000'000'000), PollResult::kReady);
    CanFrame g;
    ASSERT_TRUE(rx.receive(g));
    EXPECT_TRUE(g.sameContent(f)) << std::hex << g.id;
    EXPECT_GT(g.timestamp_ns, 0);  // kernel receive time
  }
  EXPECT_EQ(rx.counters().frames_in, 4u);
  EXPECT_EQ(tx.counters().frames_out + tx.txBacklog(), 4u);
  // The tx-only socket got nothing back.
  CanFrame g;
  EXPECT_FALSE(tx.receive(g));
}

TEST(SocketCan, VcanKernelFilterFromConfig) {
  SKIP_WITHOUT_SOCKETCAN();
  FilterList motor;
  ASSERT_TRUE(buildBusFilters(0, motor));  // master id 0 only
  SocketCanBus rx("vcan0", motor);
  SocketCanBus tx("vcan0", FilterList{});
  SKIP_WITHOUT_VCAN0(rx);
  ASSERT_EQ(tx.open(), Status::kOk);
  ASSERT_TRUE(accepted(tx.send(frame(0x001, 8))));        // a command to motor 1: filtered out
  ASSERT_TRUE(accepted(tx.send(frame(0x000, 6, true))));  // extended id 0: filtered out
  ASSERT_TRUE(accepted(tx.send(frame(0x000, 6))));        // a reply: passes
  ASSERT_EQ(rx.poll(0, 1'000'000'000), PollResult::kReady);
  CanFrame g;
  ASSERT_TRUE(rx.receive(g));
  EXPECT_EQ(g.id, 0u);
  EXPECT_FALSE(g.extended);
  EXPECT_EQ(rx.poll(0, 50'000'000), PollResult::kTimeout);
}

TEST(SocketCan, VcanErrorFramesSetStateAndCounters) {
  SKIP_WITHOUT_SOCKETCAN();
  SocketCanBus rx("vcan0", FilterList{});  // no data frames, error frames only
  SKIP_WITHOUT_VCAN0(rx);
  // A plain raw socket injects error frames (vcan echoes whatever is written).
  const int raw = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(raw, 0);
  ifreq ifr{};
  std::snprintf(ifr.ifr_name, sizeof(ifr.ifr_name), "vcan0");
  ASSERT_EQ(::ioctl(raw, SIOCGIFINDEX, &ifr), 0);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  ASSERT_EQ(::bind(raw, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
  auto inject = [&](uint32_t classes, uint8_t d1) {
    can_frame cf{};
    cf.can_id = CAN_ERR_FLAG | classes;
    cf.can_dlc = 8;
    cf.data[1] = d1;
    return ::write(raw, &cf, sizeof(cf)) == ssize_t(sizeof(cf));
  };
  ASSERT_TRUE(inject(0x004, 0x10));  // CRTL rx passive
  ASSERT_TRUE(inject(0x040, 0));     // bus-off
  // Error frames are not delivered: poll waits out its deadline, having
  // consumed them.
  EXPECT_EQ(rx.poll(0, 200'000'000), PollResult::kTimeout);
  EXPECT_EQ(rx.counters().error_frames, 2u);
  EXPECT_EQ(rx.counters().bus_off_events, 1u);
  EXPECT_EQ(rx.state(), BusState::kBusOff);
  EXPECT_TRUE(rx.lastErrorFrame().bus_off);
  ASSERT_TRUE(inject(0x100, 0));  // restarted
  EXPECT_EQ(rx.poll(0, 200'000'000), PollResult::kTimeout);
  EXPECT_EQ(rx.state(), BusState::kActive);
  EXPECT_EQ(rx.counters().restarts, 1u);
  // With delivery on, the caller sees them as error frames.
  SocketCanOptions o;
  o.deliver_error_frames = true;
  SocketCanBus rx2("vcan0", FilterList{}, o);
  ASSERT_EQ(rx2.open(), Status::kOk);
  ASSERT_TRUE(inject(0x040, 0));
  ASSERT_EQ(rx2.poll(0, 1'000'000'000), PollResult::kReady);
  CanFrame g;
  ASSERT_TRUE(rx2.receive(g));
  EXPECT_TRUE(g.error);
  EXPECT_EQ(g.id, 0x040u);
  EXPECT_EQ(rx2.counters().frames_in, 0u);  // error frames are not data frames
  ::close(raw);
}

// The VM script (tests/unit/can_bus/run_in_vm.sh) also creates vcan1 (left
// down) and vcan2 (up, deleted by the test). Elsewhere these skip.
TEST(SocketCan, VcanDownInterfaceIsReported) {
  SKIP_WITHOUT_SOCKETCAN();
  SocketCanBus bus("vcan1", FilterList::all());
  const Status s = bus.open();
  if (s == Status::kNoDevice) GTEST_SKIP() << "no vcan1 (created down by run_in_vm.sh)";
  EXPECT_EQ(s, Status::kNetDown);
  EXPECT_TRUE(contains(bus.lastError(), "vcan1")) << bus.lastError();
  EXPECT_TRUE(contains(bus.lastError(), "interface is down")) << bus.lastError();
}

TEST(SocketCan, VcanRemovedWhileOpenStopsTheBus) {
  SKIP_WITHOUT_SOCKETCAN();
  SocketCanBus bus("vcan2", FilterList::all());
  const Status s = bus.open();
  if (s == Status::kNoDevice || s == Status::kNetDown) GTEST_SKIP() << "no vcan2 up (created by run_in_vm.sh)";
  ASSERT_EQ(s, Status::kOk) << bus.lastError();
  ASSERT_EQ(std::system("ip link del dev vcan2"), 0);
  EXPECT_EQ(bus.poll(0, 1'000'000'000), PollResult::kDown);
  EXPECT_EQ(bus.state(), BusState::kStopped);
  EXPECT_TRUE(contains(bus.lastError(), "vcan2")) << bus.lastError();
  EXPECT_TRUE(contains(bus.lastError(), "ENODEV")) << bus.lastError();
  EXPECT_GE(bus.counters().io_errors, 1u);
}
