// The firmware I/O path, the safety supervisor, the start-up sequence and
// the emulator allocate nothing per tick: global operator new is replaced
// by a counting one and Eigen's runtime malloc guard is off while 3000
// ticks of start-up, control and faults run through the in-process buses.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>

#include "drivers/can/inproc_bus.hpp"
#include "firmware/io/robot_io.hpp"
#include "firmware/safety/safety_supervisor.hpp"
#include "firmware/startup/startup_sequence.hpp"
#include "hil/emulator/actuator_emulator.hpp"
#include "tests/unit/firmware_io/fw_rig.hpp"

#include "tests/counting_allocator/counting_allocator.hpp"

using namespace omnileap;

TEST(NoHeap, StartupControlAndFaultsThroughCanDoNotAllocate) {
  auto links = std::make_unique<can::InProcLink[]>(fw::kIoBuses);
  can::CanBus* fw_ends[fw::kIoBuses];
  can::CanBus* model_ends[hil::kEmuBuses];
  for (int b = 0; b < fw::kIoBuses; ++b) {
    fw_ends[b] = &links[b].a();
    model_ends[b] = &links[b].b();
  }
  auto sim = std::make_unique<hil::RobotSimulator>();
  rig::placeLyingDown(*sim);
  auto emu = std::make_unique<hil::ActuatorEmulator>(*sim, model_ends);
  for (int k = 0; k < 800; ++k) emu->tick();
  auto io = std::make_unique<fw::RobotIo>(fw_ends);
  auto sup = std::make_unique<fw::SafetySupervisor>();
  auto seq = std::make_unique<fw::StartupSequence>();
  ActuatorCommand stand;
  for (int j = 0; j < kNumJoints; ++j) {
    stand.joint[j].q_ref = config::kStandJoint[j % kJointsPerLeg];
    stand.joint[j].kp = 80.0;
    stand.joint[j].kd = 3.0;
  }
  seq->start();
  const long before = g_allocs.load();
  Eigen::internal::set_is_malloc_allowed(false);
  int done_at = -1;
  for (int64_t t = 0; t < 3000; ++t) {
    io->receive(t, double(t) * 1e-3);
    if (!seq->done()) {
      const fw::StartupOutput& o = seq->tick(io->health(), io->sensors());
      for (int i = 0; i < o.n_enter; ++i) io->sendSpecial(o.enter_joint[i], actuator::SpecialCommand::kEnterMotorMode);
      if (o.send_command) io->send(sup->filter(o.command));
      if (seq->done()) {
        sup->arm(t);
        done_at = int(t);
      }
    } else {
      if (t == done_at + 100) emu->setBusOff(1);
      if (t == done_at + 150) emu->clearBusOff(1);
      if (t == done_at + 200) sup->clearSafe(io->health(), false);
      if (t == done_at + 300) emu->setImuFault(hil::ImuFault::kNaN);
      io->send(sup->step(io->health(), false, stand));
    }
    emu->tick(1e-3);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(g_allocs.load() - before, 0);
  ASSERT_GE(done_at, 0) << fw::toString(seq->state()) << ": " << seq->faultText();
  EXPECT_TRUE(sup->safe());  // the NaN IMU at the end
  EXPECT_EQ(sup->firstCause(), uint32_t(fw::kFaultImuStale));
}
