// --fault SPEC (hil/emulator/fault_spec): the text parses into exactly the
// fault it names (kind, target, start and length in ticks, parameters), every
// malformed text is refused with a message naming what is wrong, the
// canonical text parses back to the same fault, and the injector starts and
// clears each fault at its tick, seen on the wire: dropped, delayed, forged
// and corrupted replies, flood frames, bus-off.
#include <gtest/gtest.h>

#include <string>

#include "hil/emulator/fault_spec.hpp"
#include "tests/unit/firmware_io/fw_rig.hpp"

using namespace omnileap;
using hil::FaultKind;
using hil::FaultSpec;

namespace {

FaultSpec parseOk(const char* t) {
  FaultSpec f;
  char err[320] = "";
  EXPECT_TRUE(hil::parseFaultSpec(t, f, err, sizeof err)) << t << ": " << err;
  return f;
}

std::string parseErr(const char* t) {
  FaultSpec f;
  char err[320] = "";
  EXPECT_FALSE(hil::parseFaultSpec(t, f, err, sizeof err)) << t;
  return err;
}

// Replies of joint j the model sent during tick `tick`.
int repliesOf(const rig::Rig& r, int64_t tick, int j) {
  const config::JointCanMap& jm = config::kCanMap.joint[j];
  int n = 0;
  for (const rig::Tapped& t : r.toFirmware()) {
    if (t.tick != tick || t.bus != jm.bus || t.frame.dlc < 6) continue;
    if (t.frame.data[0] == jm.motor_id) ++n;
  }
  return n;
}

// Every motor commanded each tick (a zero command), so each answers once.
void tickAll(rig::Rig& r, hil::FaultInjector& inj) {
  r.receive();
  r.send(ActuatorCommand{});
  inj.beforeTick(r.emu());
  r.finish();
}

}  // namespace

TEST(FaultSpec, ParsesEveryKindWithItsTargetTimesAndParameters) {
  FaultSpec f = parseOk("drop:motor=4,at=2.5s");
  EXPECT_EQ(f.kind, FaultKind::kDrop);
  EXPECT_EQ(f.motor, 4);
  EXPECT_EQ(f.bus, -1);
  EXPECT_EQ(f.at_tick, 2500);
  EXPECT_EQ(f.for_ticks, -1);
  f = parseOk("drop:bus=3,at=300ms,for=20ms");
  EXPECT_EQ(f.bus, 3);
  EXPECT_EQ(f.at_tick, 300);
  EXPECT_EQ(f.for_ticks, 20);
  f = parseOk("corrupt:bus=1,rate=0.01");
  EXPECT_EQ(f.kind, FaultKind::kCorrupt);
  EXPECT_EQ(f.bus, 1);
  EXPECT_DOUBLE_EQ(f.rate, 0.01);
  EXPECT_DOUBLE_EQ(parseOk("corrupt:bus=0").rate, 1.0);
  EXPECT_EQ(parseOk("imu:stop,at=3s").imu, hil::ImuFault::kStopped);
  EXPECT_EQ(parseOk("imu:stop,at=3s").at_tick, 3000);
  EXPECT_EQ(parseOk("imu:nan").imu, hil::ImuFault::kNaN);
  EXPECT_EQ(parseOk("imu:saturate").imu, hil::ImuFault::kSaturated);
  EXPECT_EQ(parseOk("busoff:bus=2").bus, 2);
  EXPECT_EQ(parseOk("busoff:bus=4").bus, 4);  // the IMU bus
  f = parseOk("delay:motor=7,ms=3");
  EXPECT_EQ(f.motor, 7);
  EXPECT_EQ(f.delay_ticks, 3);
  EXPECT_DOUBLE_EQ(parseOk("flood:bus=0,fpt=400").frames_per_tick, 400.0);
  EXPECT_DOUBLE_EQ(parseOk("flood:bus=0,fps=400").frames_per_tick, 0.4);
  f = parseOk("forge:motor=2,q=12.5,at=1s");
  EXPECT_EQ(f.kind, FaultKind::kForge);
  EXPECT_DOUBLE_EQ(f.q, 12.5);
}

TEST(FaultSpec, RefusesMalformedTextNamingTheProblem) {
  struct Bad {
    const char* text;
    const char* says;
  } bad[] = {
      {"", "empty"},
      {"dorp:motor=4", "unknown fault 'dorp'"},
      {"drop", "one of motor=J, bus=B"},
      {"drop:motor=4,bus=1", "one of motor=J, bus=B"},
      {"drop:motr=4", "unknown key 'motr'"},
      {"drop:motor=12", "from 0 to 11"},
      {"drop:motor=-1", "from 0 to 11"},
      {"drop:motor=4x", "not '4x'"},
      {"drop:motor=", "not ''"},
      {"drop:motor=4,motor=5", "motor given twice"},
      {"drop:motor=4,", "trailing ','"},
      {"drop:motor=4,,at=1s", "empty item"},
      {"drop:motor=4,at=2.5", "time like 2.5s"},
      {"drop:motor=4,at=-1s", "time like 2.5s"},
      {"drop:motor=4,at=0.5ms", "whole ms"},
      {"drop:motor=4,at=1e400s", "time like"},
      {"drop:motor=4,at=nans", "time like"},
      {"drop:motor=4,for=0ms", "duration"},
      {"drop:bus=4", "a motor bus"},
      {"drop:motor=4,rate=0.5", "drop takes no 'rate'"},
      {"corrupt:rate=0.5", "needs bus=B"},
      {"corrupt:bus=1,rate=0", "(0, 1]"},
      {"corrupt:bus=1,rate=1.5", "(0, 1]"},
      {"imu", "needs a mode"},
      {"imu:explode", "unknown IMU fault 'explode'"},
      {"imu:at=1s", "needs a mode"},
      {"busoff:bus=5", "from 0 to 4"},
      {"delay:motor=7", "needs motor=J and ms=D"},
      {"delay:motor=7,ms=17", "from 1 to 16"},
      {"flood:bus=0", "fpt=N or fps=N"},
      {"flood:bus=0,fpt=1,fps=1", "one of fpt, fps"},
      {"flood:bus=0,fpt=0", "from 1 to 10000"},
      {"forge:motor=1,q=inf", "from -100 to 100"},
      {"forge:motor=1,q=1e308", "from -100 to 100"},
      {"forge:motor=1", "needs motor=J and q=RAD"},
      {"busoff:2", "not key=value"},
  };
  for (const Bad& b : bad) {
    const std::string e = parseErr(b.text);
    EXPECT_NE(e.find(b.says), std::string::npos) << "'" << b.text << "' -> " << e;
    EXPECT_EQ(e.rfind("--fault '", 0), 0u) << e;
  }
}

TEST(FaultSpec, CanonicalTextParsesBackToTheSameFault) {
  for (const char* t : {"drop:motor=4,at=2.5s", "drop:bus=2,at=1s,for=50ms", "corrupt:bus=1,rate=0.25", "imu:nan,at=3s",
                        "busoff:bus=2", "delay:motor=7,ms=3", "flood:bus=0,fpt=400", "forge:motor=2,q=-1.5"}) {
    const FaultSpec a = parseOk(t);
    char canon[128];
    hil::formatFaultSpec(a, canon, sizeof canon);
    const FaultSpec b = parseOk(canon);
    EXPECT_EQ(a.kind, b.kind) << canon;
    EXPECT_EQ(a.motor, b.motor) << canon;
    EXPECT_EQ(a.bus, b.bus) << canon;
    EXPECT_EQ(a.imu, b.imu) << canon;
    EXPECT_EQ(a.at_tick, b.at_tick) << canon;
    EXPECT_EQ(a.for_ticks, b.for_ticks) << canon;
    EXPECT_DOUBLE_EQ(a.rate, b.rate) << canon;
    EXPECT_EQ(a.delay_ticks, b.delay_ticks) << canon;
    EXPECT_DOUBLE_EQ(a.frames_per_tick, b.frames_per_tick) << canon;
    EXPECT_DOUBLE_EQ(a.q, b.q) << canon;
  }
}

// drop:motor=4 from tick 5 for 3 ticks: replies in ticks 0..4, none in 5..7, back from 8.
TEST(FaultInjector, DropStartsAndClearsAtItsTicks) {
  rig::Rig r;
  hil::FaultInjector inj;
  ASSERT_TRUE(inj.add(parseOk("drop:motor=4,at=5ms,for=3ms")));
  for (int k = 0; k < 12; ++k) tickAll(r, inj);
  for (int64_t t = 0; t < 12; ++t) {
    const int want = (t >= 5 && t < 8) ? 0 : 1;
    EXPECT_EQ(repliesOf(r, t, 4), want) << "tick " << t;
    EXPECT_EQ(repliesOf(r, t, 5), 1) << "tick " << t;  // another motor of the bus is untouched
  }
  EXPECT_EQ(inj.startedTick(0), 5);
}

// delay:motor=7,ms=3 from tick 4: that motor's replies stop for 3 ticks, then
// one per tick again, each the state of 3 ticks before (its position field
// equals the undelayed reply of that tick, seen on a twin rig).
TEST(FaultInjector, DelayHoldsRepliesForTheirTicksAndKeepsTheirOrder) {
  rig::Rig r, twin;
  hil::FaultInjector inj, none;
  ASSERT_TRUE(inj.add(parseOk("delay:motor=7,ms=3,at=4ms")));
  for (int k = 0; k < 12; ++k) {
    tickAll(r, inj);
    tickAll(twin, none);
  }
  for (int64_t t = 0; t < 12; ++t) EXPECT_EQ(repliesOf(r, t, 7), (t >= 4 && t < 7) ? 0 : 1) << "tick " << t;
  const config::JointCanMap& jm = config::kCanMap.joint[7];
  auto replyAt = [&](const rig::Rig& g, int64_t tick) {
    for (const rig::Tapped& t : g.toFirmware())
      if (t.tick == tick && t.bus == jm.bus && t.frame.dlc >= 6 && t.frame.data[0] == jm.motor_id) return t.frame;
    return can::CanFrame{};
  };
  for (int64_t t = 7; t < 12; ++t) EXPECT_TRUE(replyAt(r, t).sameContent(replyAt(twin, t - 3))) << "tick " << t;
}

// forge: the reply of joint 2 decodes to the forged joint position.
TEST(FaultInjector, ForgedReplyCarriesTheForgedPosition) {
  rig::Rig r;
  hil::FaultInjector inj;
  ASSERT_TRUE(inj.add(parseOk("forge:motor=2,q=1.25,at=2ms")));
  for (int k = 0; k < 5; ++k) tickAll(r, inj);
  r.receive();
  const double step = actuator::quantStep(config::kProtocol.p_min, config::kProtocol.p_max, actuator::kPosBits);
  EXPECT_NEAR(r.io().sensors().joints.q[2], 1.25, step * config::kCanMap.joint[2].extra_ratio + 1e-12);
}

// corrupt rate 1: every reply on the bus unparseable; other buses untouched.
// flood: exactly N frames of ID 0x7EF per tick on the bus.
TEST(FaultInjector, CorruptAndFloodShowOnTheWire) {
  rig::Rig r;
  hil::FaultInjector inj;
  ASSERT_TRUE(inj.add(parseOk("corrupt:bus=1,at=2ms")));
  ASSERT_TRUE(inj.add(parseOk("flood:bus=2,fpt=7,at=3ms")));
  for (int k = 0; k < 6; ++k) tickAll(r, inj);
  int corrupt_late = 0, corrupt_early = 0, good_bus0 = 0, flood = 0;
  for (const rig::Tapped& t : r.toFirmware()) {
    if (t.bus == 1 && t.frame.dlc == 3) (t.tick >= 2 ? corrupt_late : corrupt_early)++;
    if (t.bus == 0 && t.frame.dlc == 6) ++good_bus0;
    if (t.bus == 2 && t.frame.id == 0x7EF) ++flood;
  }
  EXPECT_EQ(corrupt_early, 0);
  EXPECT_EQ(corrupt_late, 4 * 3);  // ticks 2..5, three motors on bus 1
  EXPECT_EQ(good_bus0, 6 * 3);
  EXPECT_EQ(flood, 3 * 7);  // ticks 3..5
  EXPECT_EQ(inj.floodFrames(), 21u);
}

// busoff: the firmware's RobotIo sees the bus off from the tick after, and
// back once the fault is cleared (restart error frame).
TEST(FaultInjector, BusOffIsSeenAndClearedByTheFirmware) {
  rig::Rig r;
  hil::FaultInjector inj;
  ASSERT_TRUE(inj.add(parseOk("busoff:bus=2,at=3ms,for=4ms")));
  bool seen[10] = {};
  for (int k = 0; k < 10; ++k) {
    tickAll(r, inj);
    seen[k] = r.io().busOff(2);
  }
  // receive() of tick k reads what the model sent in tick k-1.
  for (int k = 0; k < 10; ++k) EXPECT_EQ(seen[k], k >= 4 && k <= 7) << "tick " << k;
}

TEST(FaultInjector, HoldsAtMostEightFaults) {
  hil::FaultInjector inj;
  for (int i = 0; i < hil::FaultInjector::kMax; ++i) EXPECT_TRUE(inj.add(parseOk("imu:nan")));
  EXPECT_FALSE(inj.add(parseOk("imu:nan")));
}
