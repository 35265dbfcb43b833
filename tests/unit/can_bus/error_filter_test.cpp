// Error-frame decoder on constructed frames, and the receive-filter builder.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>

#include <string>

#include "drivers/can/can_error.hpp"
#include "drivers/can/can_filter.hpp"

using namespace omnileap;
using namespace omnileap::can;

// The decoder repeats the kernel's constants: check them against the header.
static_assert(err::kTxTimeout == CAN_ERR_TX_TIMEOUT && err::kLostArb == CAN_ERR_LOSTARB &&
              err::kCrtl == CAN_ERR_CRTL && err::kProt == CAN_ERR_PROT && err::kTrx == CAN_ERR_TRX &&
              err::kAck == CAN_ERR_ACK && err::kBusOff == CAN_ERR_BUSOFF && err::kBusError == CAN_ERR_BUSERROR &&
              err::kRestarted == CAN_ERR_RESTARTED && err::kCnt == CAN_ERR_CNT && err::kErrMask == CAN_ERR_MASK);
static_assert(err::kCrtlRxOverflow == CAN_ERR_CRTL_RX_OVERFLOW && err::kCrtlTxOverflow == CAN_ERR_CRTL_TX_OVERFLOW &&
              err::kCrtlRxWarning == CAN_ERR_CRTL_RX_WARNING && err::kCrtlTxWarning == CAN_ERR_CRTL_TX_WARNING &&
              err::kCrtlRxPassive == CAN_ERR_CRTL_RX_PASSIVE && err::kCrtlTxPassive == CAN_ERR_CRTL_TX_PASSIVE &&
              err::kCrtlActive == CAN_ERR_CRTL_ACTIVE);
static_assert(err::kProtBit == CAN_ERR_PROT_BIT && err::kProtForm == CAN_ERR_PROT_FORM &&
              err::kProtStuff == CAN_ERR_PROT_STUFF && err::kProtBit0 == CAN_ERR_PROT_BIT0 &&
              err::kProtBit1 == CAN_ERR_PROT_BIT1 && err::kProtOverload == CAN_ERR_PROT_OVERLOAD &&
              err::kProtActive == CAN_ERR_PROT_ACTIVE && err::kProtTx == CAN_ERR_PROT_TX);
static_assert(kExactStdMask == (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_SFF_MASK));
static_assert(kExactExtMask == (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_EFF_MASK));

namespace {
CanFrame errFrame(uint32_t classes, std::initializer_list<uint8_t> bytes) {
  CanFrame f;
  f.error = true;
  f.id = classes;
  f.dlc = 8;  // error frames are always 8 bytes (CAN_ERR_DLC)
  int i = 0;
  for (uint8_t b : bytes) f.data[i++] = b;
  return f;
}
std::string describe(const ErrorInfo& e) {
  char buf[160];
  describeError(e, buf, sizeof(buf));
  return buf;
}
}  // namespace

TEST(ErrorFrame, BusOff) {
  const ErrorInfo e = decodeErrorFrame(errFrame(CAN_ERR_BUSOFF, {}));
  EXPECT_TRUE(e.bus_off);
  EXPECT_FALSE(e.controller);
  EXPECT_FALSE(e.restarted);
  EXPECT_EQ(stateAfter(BusState::kPassive, e), BusState::kBusOff);
  EXPECT_EQ(describe(e), "bus-off");
}

TEST(ErrorFrame, ControllerRxPassiveWithCounters) {
  // What a driver sends on entering rx error-passive: CRTL + CNT, data[1] =
  // RX_PASSIVE (0x10), data[6] = tec 12, data[7] = rec 130.
  const ErrorInfo e = decodeErrorFrame(errFrame(CAN_ERR_CRTL | CAN_ERR_CNT, {0, 0x10, 0, 0, 0, 0, 12, 130}));
  EXPECT_TRUE(e.controller);
  EXPECT_TRUE(e.rx_passive);
  EXPECT_FALSE(e.tx_passive);
  EXPECT_FALSE(e.rx_warning);
  EXPECT_TRUE(e.has_counters);
  EXPECT_EQ(e.tx_errors, 12);
  EXPECT_EQ(e.rx_errors, 130);
  EXPECT_EQ(stateAfter(BusState::kActive, e), BusState::kPassive);
  EXPECT_EQ(describe(e), "controller: rx-passive tec=12 rec=130");
}

TEST(ErrorFrame, ControllerWarningAndOverflowFlags) {
  const ErrorInfo e = decodeErrorFrame(errFrame(CAN_ERR_CRTL, {0, 0x01 | 0x08}));  // rx overflow + tx warning
  EXPECT_TRUE(e.rx_overflow);
  EXPECT_TRUE(e.tx_warning);
  EXPECT_FALSE(e.tx_overflow);
  EXPECT_FALSE(e.rx_warning);
  EXPECT_EQ(stateAfter(BusState::kActive, e), BusState::kWarning);
}

TEST(ErrorFrame, RestartedAndBackToActive) {
  const ErrorInfo r = decodeErrorFrame(errFrame(CAN_ERR_RESTARTED, {}));
  EXPECT_TRUE(r.restarted);
  EXPECT_EQ(stateAfter(BusState::kBusOff, r), BusState::kActive);
  const ErrorInfo a = decodeErrorFrame(errFrame(CAN_ERR_CRTL, {0, 0x40}));
  EXPECT_TRUE(a.back_to_active);
  EXPECT_EQ(stateAfter(BusState::kPassive, a), BusState::kActive);
}

TEST(ErrorFrame, ProtocolAckLostArbitrationTransceiver) {
  // Stuff error (0x04) on transmission (0x80) at location ACK slot (0x19),
  // no ACK, lost arbitration at bit 7, transceiver status 0x04 (CANH short to BAT).
  const ErrorInfo e = decodeErrorFrame(errFrame(CAN_ERR_PROT | CAN_ERR_ACK | CAN_ERR_LOSTARB | CAN_ERR_TRX,
                                                {7, 0, 0x84, 0x19, 0x04}));
  EXPECT_TRUE(e.protocol);
  EXPECT_EQ(e.prot_type, 0x84);
  EXPECT_EQ(e.prot_location, 0x19);
  EXPECT_TRUE(e.no_ack);
  EXPECT_TRUE(e.lost_arbitration);
  EXPECT_EQ(e.arbitration_bit, 7);
  EXPECT_TRUE(e.transceiver);
  EXPECT_EQ(e.trx_status, 0x04);
  EXPECT_FALSE(e.bus_off);
  EXPECT_EQ(stateAfter(BusState::kWarning, e), BusState::kWarning);  // no state information
  EXPECT_EQ(describe(e), "lost-arbitration protocol: stuff on-tx transceiver no-ack");
}

TEST(ErrorFrame, CountersAloneUseIsoThresholds) {
  EXPECT_EQ(stateAfter(BusState::kActive, decodeErrorFrame(errFrame(CAN_ERR_CNT, {0, 0, 0, 0, 0, 0, 95, 0}))),
            BusState::kActive);
  EXPECT_EQ(stateAfter(BusState::kActive, decodeErrorFrame(errFrame(CAN_ERR_CNT, {0, 0, 0, 0, 0, 0, 96, 0}))),
            BusState::kWarning);
  EXPECT_EQ(stateAfter(BusState::kActive, decodeErrorFrame(errFrame(CAN_ERR_CNT, {0, 0, 0, 0, 0, 0, 3, 128}))),
            BusState::kPassive);
  // Counters never lift a bus-off controller (only RESTARTED does).
  EXPECT_EQ(stateAfter(BusState::kBusOff, decodeErrorFrame(errFrame(CAN_ERR_CNT, {0, 0, 0, 0, 0, 0, 0, 0}))),
            BusState::kBusOff);
}

TEST(ErrorFrame, ShortFrameAndUnknownClasses) {
  CanFrame f = errFrame(CAN_ERR_CRTL, {0, 0x10});
  f.dlc = 1;  // data[1] missing
  const ErrorInfo e = decodeErrorFrame(f);
  EXPECT_TRUE(e.short_frame);
  EXPECT_FALSE(e.rx_passive);
  const ErrorInfo u = decodeErrorFrame(errFrame(0x400, {}));
  EXPECT_TRUE(u.unknown_classes);
  EXPECT_EQ(stateAfter(BusState::kActive, u), BusState::kActive);
}

TEST(Filters, MotorBusGetsExactlyTheMasterIdReply) {
  FilterList l;
  ASSERT_TRUE(buildBusFilters(0, l));
  ASSERT_EQ(l.count, 1u);
  EXPECT_FALSE(l.accept_all);
  EXPECT_EQ(l.filter[0].can_id, config::kProtocol.master_id);
  EXPECT_EQ(l.filter[0].can_mask, CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_SFF_MASK);
}

TEST(Filters, ImuBusAndCustomMaps) {
  const config::ImuCanParams imu{0, 0x100, 0x101, 0x102, 1.0, 1.0};  // IMU shares bus 0
  FilterList l;
  ASSERT_TRUE(buildBusFilters(config::kProtocol, config::kCanMap, imu, 0, l));
  ASSERT_EQ(l.count, 4u);
  EXPECT_EQ(l.filter[1].can_id, 0x100u);
  EXPECT_EQ(l.filter[2].can_id, 0x101u);
  EXPECT_EQ(l.filter[3].can_id, 0x102u);
  // A bus with neither motors nor IMU: false and an empty (receive-nothing) list.
  const config::ImuCanParams imu7{7, 0x100, 0x101, 0x102, 1.0, 1.0};
  EXPECT_FALSE(buildBusFilters(config::kProtocol, config::kCanMap, imu7, 5, l));
  EXPECT_EQ(l.count, 0u);
  EXPECT_FALSE(l.accept_all);
  // IMU-only bus: three filters, no master id.
  ASSERT_TRUE(buildBusFilters(config::kProtocol, config::kCanMap, imu7, 7, l));
  EXPECT_EQ(l.count, 3u);
  EXPECT_FALSE(buildBusFilters(config::kProtocol, config::kCanMap, imu7, -1, l));
}

TEST(Filters, SocketCanMatchRule) {
  FilterList l;
  ASSERT_TRUE(l.addExactStd(0x000));
  CanFrame f;  // std id 0, data
  EXPECT_TRUE(l.matches(f));
  f.id = 1;
  EXPECT_FALSE(l.matches(f));
  f.id = 0;
  f.extended = true;  // extended id 0 is another frame
  EXPECT_FALSE(l.matches(f));
  f.extended = false;
  f.rtr = true;  // remote frame with the same id is not a reply
  EXPECT_FALSE(l.matches(f));
  // Masked range 0x100-0x10F, and an inverted filter "everything but 0x7FF".
  FilterList r;
  ASSERT_TRUE(r.add(0x100, 0x7F0));
  CanFrame g;
  g.id = 0x10A;
  EXPECT_TRUE(r.matches(g));
  g.id = 0x110;
  EXPECT_FALSE(r.matches(g));
  FilterList inv;
  ASSERT_TRUE(inv.add(0x7FF | CAN_INV_FILTER, CAN_SFF_MASK));
  g.id = 0x7FF;
  EXPECT_FALSE(inv.matches(g));
  g.id = 0x7FE;
  EXPECT_TRUE(inv.matches(g));
  EXPECT_TRUE(FilterList::all().matches(g));
  EXPECT_FALSE(FilterList{}.matches(g));
}

TEST(Filters, CapacityAndDuplicates) {
  FilterList l;
  for (uint32_t i = 0; i < kMaxFilters; ++i) ASSERT_TRUE(l.addExactStd(i));
  EXPECT_TRUE(l.addExactStd(3));  // duplicate: fine, not added
  EXPECT_EQ(l.count, kMaxFilters);
  EXPECT_FALSE(l.addExactStd(0x200));
  EXPECT_FALSE(l.addExactStd(0x800));  // not a standard id
  EXPECT_EQ(l.count, kMaxFilters);
}
