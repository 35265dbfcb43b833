// Human-readable causes for the firmware binaries' messages: why the
// firmware is in the safe state (supervisor cause, controller reason, joint,
// bus, tick) and why the start-up failed (the silent joints, a missing IMU).
// Written into the caller's buffer (cut at its size), no heap.
#pragma once

#include <cstddef>

#include "firmware/app/firmware_app.hpp"

namespace omnileap::fwrt {

inline constexpr size_t kDescribeCap = 512;  // enough for every cause this file writes

// Return `out`.
const char* describeSafe(const fw::FirmwareApp& app, char* out, size_t cap);
const char* startupFailure(const fw::FirmwareApp& app, char* out, size_t cap);

}  // namespace omnileap::fwrt
