// SlcanBus over a real pseudo-terminal with the adapter emulator on the
// master side: open sequence, frames both ways, one byte at a time,
// garbage, timestamps, status flags, a full tty, and a hang-up.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <string>
#include <thread>

#include "drivers/slcan/slcan_bus.hpp"
#include "hil/emulator/slcan_adapter_emulator.hpp"

using namespace omnileap;
using namespace omnileap::can;
using hil::SlcanAdapterEmulator;
using hil::SlcanEmulatorOptions;

namespace {

bool contains(const char* hay, const char* needle) { return std::string(hay).find(needle) != std::string::npos; }

CanFrame mk(uint32_t id, uint8_t dlc, uint8_t seed, bool ext = false) {
  CanFrame f;
  f.id = id;
  f.dlc = dlc;
  f.extended = ext;
  for (uint8_t i = 0; i < dlc; ++i) f.data[i] = uint8_t(seed + 31 * i);
  return f;
}

// open() waits for answers, so the emulator must run meanwhile: pump it in
// a thread for the duration of the open.
Status openWith(SlcanBus& bus, SlcanAdapterEmulator& emu) {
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
  return s;
}

struct Rig {
  explicit Rig(SlcanEmulatorOptions eo = {}, SlcanOptions bo = {}, FilterList fl = FilterList::all())
      : emu(eo), bus_opts(bo), filters(fl) {}
  SlcanAdapterEmulator emu;
  SlcanOptions bus_opts;
  FilterList filters;
};

// Alternates emulator pumps and short bus polls (0.2 ms: the pty hands data
// over asynchronously) until `want` frames were received or `max_rounds` passed.
int pumpAndReceive(SlcanAdapterEmulator& emu, SlcanBus& bus, CanFrame* out, int want, int max_rounds = 20000) {
  int got = 0;
  for (int i = 0; i < max_rounds && got < want; ++i) {
    emu.pump();
    bus.poll(0, 200000);
    while (got < want && bus.receive(out[got])) ++got;
  }
  return got;
}

}  // namespace

TEST(SlcanPty, OpenSendsBitrateAndOpensTheChannel) {
  SlcanAdapterEmulator emu;
  ASSERT_TRUE(emu.start()) << emu.error();
  SlcanBus bus(emu.slavePath());
  ASSERT_EQ(openWith(bus, emu), Status::kOk) << bus.lastError();
  EXPECT_TRUE(emu.channelOpen());
  EXPECT_FALSE(emu.listenOnly());
  EXPECT_EQ(emu.bitrateCode(), 8);  // S8 = 1 Mbit/s from the config
  EXPECT_FALSE(emu.timestamps());
  EXPECT_EQ(bus.state(), BusState::kActive);
  EXPECT_STREQ(bus.name(), emu.slavePath());
  EXPECT_EQ(bus.slcanCounters().unanswered, 0u);
}

TEST(SlcanPty, HostFramesReachTheCanSideAndAreAcked) {
  SlcanAdapterEmulator emu;
  ASSERT_TRUE(emu.start());
  SlcanBus bus(emu.slavePath());
  ASSERT_EQ(openWith(bus, emu), Status::kOk) << bus.lastError();
  CanFrame rtr = mk(0x7FF, 3, 0);
  rtr.rtr = true;
  const CanFrame sent[] = {mk(0x001, 8, 1), mk(0x000, 0, 0), mk(0x1ABCDEF0, 5, 7, true), rtr};
  for (const CanFrame& f : sent) ASSERT_TRUE(accepted(bus.send(f))) << bus.lastError();
  CanFrame rx[5];
  int n = 0;
  for (int i = 0; i < 5000 && n < 4; ++i) {
    emu.pump();
    while (n < 5 && emu.canReceive(rx[n])) ++n;
    if (n < 4) std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  ASSERT_EQ(n, 4);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(rx[i].sameContent(sent[i])) << i;
  CanFrame g;
  // The z/Z acks come back; no frames, nothing malformed.
  for (int i = 0; i < 2000 && bus.slcanCounters().tx_acks < 4; ++i) {
    emu.pump();
    bus.poll(0, 1000000);
  }
  EXPECT_EQ(bus.slcanCounters().tx_acks, 4u);
  EXPECT_EQ(bus.counters().frames_out, 4u);
  EXPECT_EQ(bus.counters().malformed, 0u);
  EXPECT_FALSE(bus.receive(g));
}

TEST(SlcanPty, AdapterFramesArriveOneByteAtATime) {
  SlcanEmulatorOptions eo;
  eo.byte_at_a_time = true;
  SlcanAdapterEmulator emu(eo);
  ASSERT_TRUE(emu.start());
  SlcanBus bus(emu.slavePath());
  ASSERT_EQ(openWith(bus, emu), Status::kOk) << bus.lastError();
  const CanFrame sent[] = {mk(0x000, 6, 3), mk(0x000, 8, 200), mk(0x12345, 2, 9, true), mk(0x55, 0, 0)};
  for (const CanFrame& f : sent) ASSERT_TRUE(emu.canSend(f));
  CanFrame got[4];
  ASSERT_EQ(pumpAndReceive(emu, bus, got, 4), 4);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(got[i].sameContent(sent[i])) << i;
  EXPECT_EQ(bus.counters().frames_in, 4u);
  EXPECT_EQ(bus.counters().malformed, 0u);
  EXPECT_EQ(got[0].timestamp_ns, 0);  // no Z1: no stamp
}

// What the firmware reads after a stalled pty delivery (omnileap-robot-emu
// --lockstep, tests/vm/fw_on_slcan.sh): seven ticks of one motor bus at
// once, 3 six-byte replies and 3 "z" acks each. 7 x (3 x 18 + 3 x 2) = 420
// bytes: more than the first read takes (6 bytes per free rx slot, 384), so
// one reply is split across two reads. All 21 arrive, in order, none lost.
TEST(SlcanPty, ABurstOfSevenTicksOfRepliesIsReadWhole) {
  SlcanAdapterEmulator emu;
  ASSERT_TRUE(emu.start());
  SlcanBus bus(emu.slavePath());
  ASSERT_EQ(openWith(bus, emu), Status::kOk) << bus.lastError();
  CanFrame sent[21];
  for (int k = 0; k < 21; ++k) {
    sent[k] = mk(0x000, 6, uint8_t(k));
    sent[k].data[0] = uint8_t(1 + k % 3);  // motor id, as in a reply
    ASSERT_TRUE(emu.canSend(sent[k]));
    if (k % 3 == 2) {
      ASSERT_TRUE(emu.injectRaw("z\rz\rz\r", 6));
    }
  }
  EXPECT_EQ(emu.pendingOutput(), 420u);
  emu.pump();  // one write: the whole burst
  EXPECT_EQ(emu.pendingOutput(), 0u);
  CanFrame got[21];
  ASSERT_EQ(pumpAndReceive(emu, bus, got, 21), 21);
  for (int k = 0; k < 21; ++k) EXPECT_TRUE(got[k].sameContent(sent[k])) << k;
  EXPECT_EQ(bus.counters().malformed, 0u);
  EXPECT_EQ(bus.counters().dropped, 0u);
  EXPECT_EQ(bus.slcanCounters().tx_acks, 21u);
}

TEST(SlcanPty, GarbageIsCountedAndTheFollowingFramesSurvive) {
  SlcanAdapterEmulator emu;
  ASSERT_TRUE(emu.start());
  SlcanBus bus(emu.slavePath());
  ASSERT_EQ(openWith(bus, emu), Status::kOk) << bus.lastError();
  const char junk1[] = "\x00\xff\x13noise\r";
  ASSERT_TRUE(emu.injectRaw(junk1, sizeof(junk1) - 1));
  ASSERT_TRUE(emu.canSend(mk(0x10, 1, 1)));
  ASSERT_TRUE(emu.injectRaw("@@@", 3));  // no terminator: cut off by the next frame
  ASSERT_TRUE(emu.canSend(mk(0x11, 2, 2)));
  ASSERT_TRUE(emu.injectRaw("t12\r", 4));  // a truncated frame
  ASSERT_TRUE(emu.canSend(mk(0x12, 3, 3)));
  CanFrame got[3];
  ASSERT_EQ(pumpAndReceive(emu, bus, got, 3), 3);
  EXPECT_EQ(got[0].id, 0x10u);
  EXPECT_EQ(got[1].id, 0x11u);
  EXPECT_EQ(got[2].id, 0x12u);
  EXPECT_TRUE(got[2].sameContent(mk(0x12, 3, 3)));
  EXPECT_EQ(bus.counters().malformed, 3u);
  EXPECT_EQ(bus.state(), BusState::kActive);
}

TEST(SlcanPty, SoftwareFilterKeepsOnlyExpectedIds) {
  SlcanAdapterEmulator emu;
  ASSERT_TRUE(emu.start());
  FilterList motor;
  ASSERT_TRUE(buildBusFilters(0, motor));  // master id 0
  SlcanBus bus(emu.slavePath(), motor);
  ASSERT_EQ(openWith(bus, emu), Status::kOk) << bus.lastError();
  ASSERT_TRUE(emu.canSend(mk(0x001, 8, 0)));        // another node's command: filtered
  ASSERT_TRUE(emu.canSend(mk(0x000, 6, 5, true)));  // extended id 0: filtered
  ASSERT_TRUE(emu.canSend(mk(0x000, 6, 5)));        // a motor reply
  CanFrame got[2];
  EXPECT_EQ(pumpAndReceive(emu, bus, got, 2, 2000), 1);
  EXPECT_EQ(got[0].id, 0u);
  EXPECT_FALSE(got[0].extended);
}

TEST(SlcanPty, TimestampsAreUnwrappedAcrossTheMinute) {
  SlcanAdapterEmulator emu;
  ASSERT_TRUE(emu.start());
  SlcanOptions bo;
  bo.timestamps = true;
  SlcanBus bus(emu.slavePath(), FilterList::all(), bo);
  ASSERT_EQ(openWith(bus, emu), Status::kOk) << bus.lastError();
  EXPECT_TRUE(emu.timestamps());  // Z1 was sent
  ASSERT_TRUE(emu.canSend(mk(1, 0, 0), 59990));
  ASSERT_TRUE(emu.canSend(mk(2, 0, 0), 10));  // counter wrapped: 60010 ms
  ASSERT_TRUE(emu.canSend(mk(3, 0, 0), 25));
  CanFrame got[3];
  ASSERT_EQ(pumpAndReceive(emu, bus, got, 3), 3);
  EXPECT_EQ(got[0].timestamp_ns, 59990LL * 1000000);
  EXPECT_EQ(got[1].timestamp_ns, 60010LL * 1000000);
  EXPECT_EQ(got[2].timestamp_ns, 60025LL * 1000000);
}

TEST(SlcanPty, StatusFlagsSetStateAndCountOverruns) {
  SlcanAdapterEmulator emu;
  ASSERT_TRUE(emu.start());
  SlcanBus bus(emu.slavePath());
  ASSERT_EQ(openWith(bus, emu), Status::kOk) << bus.lastError();
  emu.setStatusFlags(slcan::status::kErrorPassive | slcan::status::kDataOverrun);
  ASSERT_EQ(bus.requestStatus(), Status::kOk);
  for (int i = 0; i < 1000 && bus.slcanCounters().status_replies == 0; ++i) {
    emu.pump();
    bus.poll(0, 100000);
  }
  ASSERT_EQ(bus.slcanCounters().status_replies, 1u);
  EXPECT_EQ(bus.slcanCounters().last_status, 0x28);
  EXPECT_EQ(bus.state(), BusState::kPassive);
  EXPECT_EQ(bus.counters().dropped, 1u);
  EXPECT_EQ(bus.counters().error_frames, 1u);
  // Flags clear after being read: the next F reports a healthy bus.
  ASSERT_EQ(bus.requestStatus(), Status::kOk);
  for (int i = 0; i < 1000 && bus.slcanCounters().status_replies < 2; ++i) {
    emu.pump();
    bus.poll(0, 100000);
  }
  EXPECT_EQ(bus.slcanCounters().last_status, 0);
  EXPECT_EQ(bus.state(), BusState::kActive);
}

TEST(SlcanPty, RefusedFramesCountAsErrors) {
  SlcanAdapterEmulator emu;
  ASSERT_TRUE(emu.start());
  SlcanOptions bo;
  bo.listen_only = true;  // the adapter refuses to transmit
  SlcanBus bus(emu.slavePath(), FilterList::all(), bo);
  ASSERT_EQ(openWith(bus, emu), Status::kOk) << bus.lastError();
  EXPECT_TRUE(emu.listenOnly());
  // Open's own "C" on a closed adapter was already refused once.
  const uint64_t before = bus.slcanCounters().error_answers;
  EXPECT_EQ(bus.counters().error_frames, 0u);
  ASSERT_TRUE(accepted(bus.send(mk(0x20, 1, 0))));
  for (int i = 0; i < 1000 && bus.slcanCounters().error_answers == before; ++i) {
    emu.pump();
    bus.poll(0, 100000);
  }
  EXPECT_EQ(bus.slcanCounters().error_answers, before + 1);
  EXPECT_EQ(bus.counters().error_frames, 1u);
  CanFrame g;
  EXPECT_FALSE(emu.canReceive(g));
}

TEST(SlcanPty, CanableStyleAdapterThatNeverAnswersStillOpens) {
  SlcanEmulatorOptions eo;
  eo.answer_commands = false;
  SlcanAdapterEmulator emu(eo);
  ASSERT_TRUE(emu.start());
  SlcanOptions bo;
  bo.answer_timeout_ms = 10;
  SlcanBus bus(emu.slavePath(), FilterList::all(), bo);
  ASSERT_EQ(openWith(bus, emu), Status::kOk) << bus.lastError();
  // The bus waited only 10 ms per command, so on a loaded host the emulator
  // may not have read the "O" yet when open() returns: the bytes are in the
  // pty, so pump until it has (at most 2 s) before asking.
  for (int i = 0; i < 10000 && !emu.channelOpen(); ++i) {
    emu.pump();
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  EXPECT_TRUE(emu.channelOpen());
  EXPECT_EQ(bus.slcanCounters().unanswered, 3u);  // C, S8 and O: each waited 10 ms, then taken as done
}

TEST(SlcanPty, FullTtyKeepsBytesAndLosesNoAcceptedFrame) {
  SlcanEmulatorOptions eo;
  eo.tx_ack_z = false;
  SlcanAdapterEmulator emu(eo);
  ASSERT_TRUE(emu.start());
  SlcanBus bus(emu.slavePath());
  ASSERT_EQ(openWith(bus, emu), Status::kOk) << bus.lastError();
  const uint64_t refused_at_open = emu.counters().refused;  // open's "C" on a closed adapter
  // The emulator stops reading: the pty fills, then the bus's own buffer.
  uint64_t accepted_frames = 0;
  Status last = Status::kOk;
  for (int i = 0; i < 200000; ++i) {
    last = bus.send(mk(uint32_t(i & 0x7FF), 8, uint8_t(i)));
    if (!accepted(last)) break;
    ++accepted_frames;
  }
  ASSERT_EQ(last, Status::kTxFull);
  EXPECT_EQ(bus.counters().tx_queue_full, 1u);
  EXPECT_EQ(bus.counters().tx_dropped, 1u);
  EXPECT_GT(bus.txPendingBytes(), 0u);
  // Drain: every accepted frame arrives, in order.
  uint64_t arrived = 0;
  bool in_order = true;
  for (int round = 0; round < 100000 && arrived < accepted_frames; ++round) {
    emu.pump();
    bus.poll(0, 100000);
    CanFrame g;
    while (emu.canReceive(g)) {
      in_order = in_order && g.id == (arrived & 0x7FF) && g.data[0] == uint8_t(arrived);
      ++arrived;
    }
  }
  EXPECT_EQ(arrived, accepted_frames);
  EXPECT_TRUE(in_order);
  EXPECT_EQ(bus.txPendingBytes(), 0u);
  EXPECT_EQ(emu.counters().refused, refused_at_open);
  EXPECT_GT(accepted_frames, kSlcanTxBytes / 22);  // at least the bus's own buffer (22-byte lines)
}

TEST(SlcanPty, HangUpReportsTheVanishedDevice) {
  SlcanAdapterEmulator emu;
  ASSERT_TRUE(emu.start());
  const std::string path = emu.slavePath();
  SlcanBus bus(path.c_str());
  ASSERT_EQ(openWith(bus, emu), Status::kOk) << bus.lastError();
  ASSERT_TRUE(emu.canSend(mk(0x1, 1, 1)));
  emu.pump();
  emu.hangUp();
  // The frame written before the hang-up is still delivered, then the bus is down.
  PollResult r = bus.poll(0, 1'000'000'000);
  CanFrame g;
  if (r == PollResult::kReady) {
    ASSERT_TRUE(bus.receive(g));
    EXPECT_EQ(g.id, 0x1u);
    r = bus.poll(0, 1'000'000'000);
  }
  EXPECT_EQ(r, PollResult::kDown);
  EXPECT_EQ(bus.state(), BusState::kStopped);
  EXPECT_FALSE(bus.isOpen());
  EXPECT_TRUE(contains(bus.lastError(), path.c_str())) << bus.lastError();
  EXPECT_TRUE(contains(bus.lastError(), "vanished")) << bus.lastError();
  EXPECT_GE(bus.counters().io_errors, 1u);
  EXPECT_EQ(bus.send(mk(0x2, 0, 0)), Status::kNetDown);
  EXPECT_FALSE(bus.receive(g));
  EXPECT_EQ(bus.poll(0, 0), PollResult::kDown);
}

TEST(SlcanPty, OpenErrorsNameTheDevice) {
  SlcanBus missing("/dev/ttyNOSUCH9");
  EXPECT_EQ(missing.open(), Status::kNoDevice);
  EXPECT_TRUE(contains(missing.lastError(), "/dev/ttyNOSUCH9")) << missing.lastError();
  EXPECT_TRUE(contains(missing.lastError(), "ENOENT")) << missing.lastError();
  SlcanBus notty("/dev/null");
  EXPECT_EQ(notty.open(), Status::kInvalid);
  EXPECT_TRUE(contains(notty.lastError(), "not a serial device")) << notty.lastError();
  SlcanOptions bad;
  bad.bitrate_code = 9;
  SlcanBus badrate("/dev/null", FilterList::all(), bad);
  EXPECT_EQ(badrate.open(), Status::kInvalid);
  EXPECT_TRUE(contains(badrate.lastError(), "S9")) << badrate.lastError();
  EXPECT_EQ(badrate.send(mk(1, 0, 0)), Status::kNetDown);
}

TEST(SlcanPty, OpenDiscardsTrafficOfAnAdapterLeftStreaming) {
  SlcanAdapterEmulator emu;
  ASSERT_TRUE(emu.start());
  // 200 frames already in flight from an earlier session (more than the rx queue holds).
  for (int i = 0; i < 200; ++i) ASSERT_TRUE(emu.injectRaw("t0016112233445566\r", 18));
  SlcanBus bus(emu.slavePath());
  ASSERT_EQ(openWith(bus, emu), Status::kOk) << bus.lastError();
  EXPECT_TRUE(emu.channelOpen());
  CanFrame g;
  int stale = 0;
  while (bus.receive(g)) ++stale;
  EXPECT_EQ(stale, 0);
  // Traffic after the open is delivered.
  ASSERT_TRUE(emu.canSend(mk(0x2, 1, 1)));
  CanFrame got[1];
  ASSERT_EQ(pumpAndReceive(emu, bus, got, 1), 1);
  EXPECT_EQ(got[0].id, 0x2u);
}
