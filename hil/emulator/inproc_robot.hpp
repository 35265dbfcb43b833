// The built-in model behind the emulated actuator boards and IMU, on the far
// ends of five in-process CAN links (buses 0..3 the legs, bus 4 the IMU):
// what `omnileap-fw-sim --sim`, the firmware's tests and the firmware tick bench
// put on the other side of the firmware's buses. Construct it statically or
// as a member (it holds the simulator, ~tens of kB); no heap.
#pragma once

#include "drivers/can/inproc_bus.hpp"
#include "hil/emulator/actuator_emulator.hpp"

namespace omnileap::hil {

struct InProcRobot {
  can::InProcLink link[kEmuBuses] = {can::InProcLink("sim0"), can::InProcLink("sim1"), can::InProcLink("sim2"),
                                     can::InProcLink("sim3"), can::InProcLink("sim4")};
  // The firmware's ends (FirmwareApp's buses) and the emulator's.
  can::CanBus* fw_side[kEmuBuses] = {&link[0].a(), &link[1].a(), &link[2].a(), &link[3].a(), &link[4].a()};
  can::CanBus* model_side[kEmuBuses] = {&link[0].b(), &link[1].b(), &link[2].b(), &link[3].b(), &link[4].b()};
  RobotSimulator sim;
  ActuatorEmulator emu{sim, model_side};

  // The model starts standing, settled on its feet.
  InProcRobot() { sim.resetStanding(); }
  InProcRobot(const InProcRobot&) = delete;
  InProcRobot& operator=(const InProcRobot&) = delete;
};

static_assert(kEmuBuses == 5, "InProcRobot names five links");

}  // namespace omnileap::hil
