#include "drivers/can/can_filter.hpp"

namespace omnileap::can {

bool FilterList::add(uint32_t can_id, uint32_t can_mask) {
  for (size_t i = 0; i < count; ++i)
    if (filter[i].can_id == can_id && filter[i].can_mask == can_mask) return true;
  if (count >= kMaxFilters) return false;
  filter[count++] = {can_id, can_mask};
  return true;
}

bool FilterList::matches(const CanFrame& f) const {
  if (accept_all || f.error) return true;
  const uint32_t rx = socketId(f);
  for (size_t i = 0; i < count; ++i) {
    const IdFilter& flt = filter[i];
    const bool inv = (flt.can_id & kInvFilter) != 0;
    const uint32_t id = flt.can_id & ~kInvFilter;
    const bool hit = (rx & flt.can_mask) == (id & flt.can_mask);
    if (hit != inv) return true;
  }
  return false;
}

bool buildBusFilters(const config::ActuatorProtocol& protocol, const config::CanMap& can_map,
                     const config::ImuCanParams& imu, int bus, FilterList& out) {
  out = FilterList{};
  if (bus < 0) return false;
  bool motors = false;
  for (const auto& j : can_map.joint) motors = motors || j.bus == bus;
  bool ok = true;
  if (motors) ok = out.addExactStd(protocol.master_id) && ok;
  if (imu.bus == bus) {
    ok = out.addExactStd(imu.quat_id) && ok;
    ok = out.addExactStd(imu.gyro_id) && ok;
    ok = out.addExactStd(imu.accel_id) && ok;
  }
  return ok && out.count > 0;
}

}  // namespace omnileap::can
