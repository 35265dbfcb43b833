// Human-readable causes for omnileap-fw's messages: why the firmware is in
// the safe state (supervisor cause, controller reason, joint, bus, tick) and
// why the start-up failed (the silent joints, a missing IMU).
#pragma once

#include <string>

#include "firmware/app/firmware_app.hpp"

namespace omnileap::fwtool {

std::string describeSafe(const fw::FirmwareApp& app);
std::string startupFailure(const fw::FirmwareApp& app);

}  // namespace omnileap::fwtool
