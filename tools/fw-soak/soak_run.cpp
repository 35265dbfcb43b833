#include "soak_run.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <new>

#include "drivers/actuator/actuator_protocol.hpp"
#include "firmware/app/run_loop.hpp"

namespace omnileap::soak {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr int kFloodPerTick = 400;
}  // namespace

long long residentBytes() {
  const int fd = open("/proc/self/statm", O_RDONLY);
  if (fd < 0) return -1;
  char buf[128];
  const ssize_t n = read(fd, buf, sizeof buf - 1);
  close(fd);
  if (n <= 0) return -1;
  buf[n] = '\0';
  // "size resident ...", in pages.
  const char* p = buf;
  while (*p && *p != ' ') ++p;
  long long pages = 0;
  for (++p; *p >= '0' && *p <= '9'; ++p) pages = pages * 10 + (*p - '0');
  return pages * sysconf(_SC_PAGESIZE);
}

const char* faultKindName(FaultKind k) {
  switch (k) {
    case FaultKind::kDropMotor: return "drop motor";
    case FaultKind::kDropBus: return "drop bus";
    case FaultKind::kCorrupt: return "corrupt replies";
    case FaultKind::kImuStopped: return "IMU stopped";
    case FaultKind::kImuNaN: return "IMU NaN";
    case FaultKind::kImuSaturated: return "IMU saturated";
    case FaultKind::kBusOff: return "bus-off";
    case FaultKind::kForgedReply: return "forged reply q=+12.5";
    case FaultKind::kFlood: return "flood 400/tick";
    case FaultKind::kCount: break;
  }
  return "?";
}

SoakRun::SoakRun(const SoakOptions& o)
    : o_(o),
      rng_(o.seed),
      map_(config::kCanMap, config::kProtocol),
      fw_buses_{&checked_[0], &checked_[1], &checked_[2], &checked_[3], &checked_[4]},
      model_buses_{&model_[0], &model_[1], &model_[2], &model_[3], &model_[4]},
      emu_(sim_, model_buses_) {
  static_assert(fw::kIoBuses == 5 && hil::kEmuBuses == 5, "five links");
  for (int b = 0; b < fw::kIoBuses; ++b) {
    checked_[b].attach(&link_[b].a(), b, &map_);
    model_[b].attach(&link_[b].b(), b, nullptr);
  }
  sim_.resetStanding();
  // A random program of 64 jumps, repeated: every direction, 0..0.2 m
  // (inside the 0.27 m reach), -30..30 deg of yaw.
  std::uniform_real_distribution<double> dir(-kPi, kPi), dist(0.0, 0.2), yaw(-kPi / 6, kPi / 6);
  for (int i = 0; i < fw::kMaxProgram; ++i) cfg_.program.cmd[i] = jump::JumpCommand{dir(rng_), dist(rng_), yaw(rng_)};
  cfg_.program.size = fw::kMaxProgram;
  cfg_.program.repeat = true;
  cfg_.program.dwell_s = 0.3;
  cfg_.rings = nullptr;          // no traffic log: the soak is about the loop
  cfg_.startup.hold_ticks = 5;   // the model starts standing (as omnileap-fw-sim --sim)
  app_ = new (app_storage_) fw::FirmwareApp(fw_buses_, clock_, cfg_);
}

int64_t SoakRun::ticksIn(double lo_s, double hi_s) {
  std::uniform_real_distribution<double> d(lo_s, hi_s);
  return int64_t(std::llround(d(rng_) * 1000.0));
}

void SoakRun::run() {
  fw::LoopHooks hooks;
  hooks.after_tick = &SoakRun::afterTick;
  hooks.ctx = this;
  const uint64_t ticks = uint64_t(std::llround(o_.sim_seconds * 1000.0));
  warm_tick_ = std::llround(std::min(o_.warmup_s, o_.sim_seconds / 6.0) * 1000.0);
  fig_.ticks = fw::runLoop(*app_, clock_, ticks, false, hooks);
  finish();
}

void SoakRun::afterTick(void* self) { static_cast<SoakRun*>(self)->onTick(); }

bool SoakRun::tippedOver() const {
  // The body's z axis more than 60 degrees from the vertical: no stand-up
  // from there.
  const Quat& q = sim_.truth().orientation;
  const double up_z = 1.0 - 2.0 * (q.x() * q.x() + q.y() * q.y());
  return up_z < std::cos(kPi / 3);
}

void SoakRun::onTick() {
  const int64_t tick = app_->tickIndex();
  if (tick == warm_tick_) fig_.rss_warm = residentBytes();
  const bool safe = app_->supervisor().safe();
  switch (stage_) {
    case Stage::kStarting:
      if (app_->mode() == fw::AppMode::kFailed) {  // the start-up refused: stand the model up, again
        ++fig_.failed_startups;
        switch (app_->startup().fault()) {
          case fw::StartupFault::kPostureOutOfRange: ++fig_.refused_posture; break;
          case fw::StartupFault::kNotUpright: ++fig_.refused_tilt; break;
          default: ++fig_.refused_other; break;
        }
        ++fig_.model_resets;
        sim_.resetStanding();
        app_->restart();
        ++fig_.recoveries;
      } else if (app_->mode() == fw::AppMode::kRun) {
        stage_ = Stage::kHealthy;
        next_fault_tick_ = tick + ticksIn(o_.gap_min_s, o_.gap_max_s);
      }
      break;
    case Stage::kHealthy:
      if (safe) {  // no fault injected: a jump went wrong
        ++fig_.safe_entries;
        ++fig_.unprovoked_safe;
        stage_ = Stage::kSettling;
        settle_until_ = tick + ticksIn(o_.settle_s, o_.settle_s);
      } else if (tick >= next_fault_tick_) {
        startFault(tick);
      }
      break;
    case Stage::kFaulted:
      if (safe && !fault_safe_) {
        fault_safe_ = true;
        ++fig_.safe_entries;
        KindFigures& k = fig_.kind[int(fault_)];
        const int64_t reaction = app_->supervisor().safeSinceTick() - fault_seen_tick_;
        if (reaction > k.max_reaction_ticks) k.max_reaction_ticks = reaction;
      }
      if (tick >= fault_end_tick_) {
        endFault();
        if (fault_safe_) {
          ++fig_.kind[int(fault_)].safe;
          stage_ = Stage::kSettling;
          settle_until_ = tick + ticksIn(o_.settle_s, o_.settle_s);
        } else {
          ++fig_.kind[int(fault_)].tolerated;
          stage_ = Stage::kHealthy;
          next_fault_tick_ = tick + ticksIn(o_.gap_min_s, o_.gap_max_s);
        }
      }
      break;
    case Stage::kSettling:
      if (tick >= settle_until_) recover();
      break;
  }
  // The model's tick, then this tick's injected frames: they reach the
  // firmware behind the model's own replies (a forged reply is the last
  // word on its motor's position).
  emu_.tick(1e-3);
  if (stage_ == Stage::kFaulted) applyFault();
  clock_.t += fw::kT.period_ns;
}

void SoakRun::startFault(int64_t tick) {
  std::uniform_int_distribution<int> kind(0, kFaultKinds - 1), leg_bus(0, config::kNumCanBuses - 1),
      any_bus(0, fw::kIoBuses - 1), joint(0, kNumJoints - 1);
  fault_ = FaultKind(kind(rng_));
  fault_bus_ = (fault_ == FaultKind::kBusOff || fault_ == FaultKind::kFlood) ? any_bus(rng_) : leg_bus(rng_);
  fault_joint_ = joint(rng_);
  fault_end_tick_ = tick + ticksIn(o_.fault_min_s, o_.fault_max_s);
  fault_seen_tick_ = tick + 1;  // the firmware's next tick is the first that can see it
  fault_safe_ = false;
  ++fig_.faults;
  ++fig_.kind[int(fault_)].injected;
  stage_ = Stage::kFaulted;
  hil::ActuatorEmulator& e = emu_;
  switch (fault_) {
    case FaultKind::kDropMotor: e.setDropReplies(fault_joint_, true); break;
    case FaultKind::kDropBus:
      for (int j = 0; j < kNumJoints; ++j)
        if (config::kCanMap.joint[j].bus == fault_bus_) e.setDropReplies(j, true);
      break;
    case FaultKind::kImuStopped: e.setImuFault(hil::ImuFault::kStopped); break;
    case FaultKind::kImuNaN: e.setImuFault(hil::ImuFault::kNaN); break;
    case FaultKind::kImuSaturated: e.setImuFault(hil::ImuFault::kSaturated); break;
    case FaultKind::kCorrupt: e.corruptNextReplies(fault_bus_, 3); break;  // then every tick (applyFault)
    case FaultKind::kBusOff:
      busoff_read0_ = model_[fault_bus_].received();
      e.setBusOff(fault_bus_);
      break;
    default: break;  // per tick (applyFault)
  }
}

void SoakRun::applyFault() {
  hil::ActuatorEmulator& e = emu_;
  if (fault_ == FaultKind::kCorrupt) {
    e.corruptNextReplies(fault_bus_, 3);  // the next tick's three replies of the bus
  } else if (fault_ == FaultKind::kForgedReply) {
    actuator::MotorReply r;
    r.motor_id = uint8_t(config::kCanMap.joint[fault_joint_].motor_id);
    r.position = config::kProtocol.p_max;
    can::CanFrame f;
    actuator::encodeReply(r, config::kProtocol, false, f);
    e.injectFrame(config::kCanMap.joint[fault_joint_].bus, f);
  } else if (fault_ == FaultKind::kFlood) {
    can::CanFrame f;
    f.id = 0x7F0u;
    f.dlc = 8;
    for (int i = 0; i < kFloodPerTick; ++i) e.injectFrame(fault_bus_, f);
  }
}

void SoakRun::endFault() {
  hil::ActuatorEmulator& e = emu_;
  for (int j = 0; j < kNumJoints; ++j) e.setDropReplies(j, false);
  e.setImuFault(hil::ImuFault::kNone);
  e.corruptNextReplies(fault_bus_, 0);
  if (fault_ == FaultKind::kBusOff) {
    fig_.busoff_discarded += model_[fault_bus_].received() - busoff_read0_;
    e.clearBusOff(fault_bus_);
  }
}

void SoakRun::recover() {
  if (tippedOver()) {
    ++fig_.model_resets;
    sim_.resetStanding();
  }
  // The controller is reset when the start-up hands over: keep its count.
  landed_before_ += uint64_t(app_->controller().status().jumps_landed);
  app_->restart();
  ++fig_.recoveries;
  stage_ = Stage::kStarting;
}

void SoakRun::finish() {
  if (stage_ == Stage::kFaulted) endFault();
  fig_.jumps_issued = uint64_t(app_->jumpsIssued());
  fig_.jumps_landed = landed_before_ + uint64_t(app_->controller().status().jumps_landed);
  for (const CheckedBus& b : checked_) {
    fig_.command_frames += b.commandFrames();
    fig_.special_frames += b.specialFrames();
    fig_.out_of_limit += b.outOfLimit();
    fig_.foreign_frames += b.foreignFrames();
    fig_.frames_sent += b.accepted();
  }
  checkCounters();
}

void SoakRun::checkCounters() {
  auto fail = [this](const char* what) {
    if (!fig_.counters_ok) return;
    fig_.counters_ok = false;
    std::snprintf(fig_.counters_error, sizeof fig_.counters_error, "%s", what);
  };
  // RobotIo: every received frame in exactly one class.
  for (int b = 0; b < fw::kIoBuses; ++b) {
    const fw::BusIoCounters& c = app_->io().counters(b);
    if (c.rx_frames != c.replies + c.imu_frames + c.malformed + c.unknown + c.error_frames)
      fail("RobotIo: received frames != replies + IMU + malformed + unknown + error frames");
  }
  // Every frame the links accepted from the firmware reached the emulator
  // (or waits in the link): commands + specials + malformed + unknown +
  // dropped at a bus-off bus + queued.
  uint64_t at_model = uint64_t(emu_.malformedFrames()) + emu_.unknownFrames() + fig_.busoff_discarded;
  for (int j = 0; j < kNumJoints; ++j)
    at_model += uint64_t(emu_.counters(j).commands) + emu_.counters(j).specials;
  for (int b = 0; b < hil::kEmuBuses; ++b) at_model += link_[b].b().pending();
  fig_.frames_at_model = at_model;
  if (at_model != fig_.frames_sent) fail("frames accepted from the firmware != frames at the model");
  // The links' accepted frames are RobotIo's transmitted frames.
  uint64_t tx = 0;
  for (int b = 0; b < fw::kIoBuses; ++b) tx += app_->io().counters(b).tx_frames;
  // (start-up specials go through sendSpecial, which RobotIo counts too)
  if (tx != fig_.frames_sent) fail("RobotIo tx_frames != frames the links accepted");
  // Faults: each one ended in the safe state or was tolerated (or is the last, cut by the end).
  uint64_t injected = 0, settled = 0;
  for (const KindFigures& k : fig_.kind) {
    injected += k.injected;
    settled += k.safe + k.tolerated;
  }
  if (injected != fig_.faults || settled + (stage_ == Stage::kFaulted ? 1 : 0) != fig_.faults)
    fail("faults injected != faults that ended in the safe state or were tolerated");
  // Each safe-state entry got one recovery command (but the last, if the run ended first).
  const uint64_t pending = (stage_ == Stage::kSettling || (stage_ == Stage::kFaulted && fault_safe_)) ? 1 : 0;
  if (fig_.recoveries != fig_.safe_entries - pending + fig_.failed_startups)
    fail("recovery commands != safe-state entries + failed start-ups");
  if (uint64_t(app_->restarts()) != fig_.recoveries) fail("FirmwareApp::restarts() != recovery commands");
}

}  // namespace omnileap::soak
