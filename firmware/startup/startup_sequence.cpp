#include "firmware/startup/startup_sequence.hpp"

#include <cmath>
#include <cstdio>

#include "drivers/actuator/actuator_bus_map.hpp"

namespace omnileap::fw {

namespace {
// A leg that lies against its mechanical stop (a damped robot that sank onto
// its trunk folds its knees onto the 2.8 rad stop) reads a little beyond the
// range: the stop gives under the leg's load and the encoder's zero is
// calibrated to a few hundredths of a radian. 0.05 rad (3 deg) accepts that
// and still refuses a reading no joint can take.
constexpr double kPostureMargin = 0.05;
// A trunk on its side or back cannot stand up on its legs (the stand-up
// would wave them in the air), and the controller goes SAFE at once beyond
// its tilt limit: the same limit here, so that the start-up says why
// instead of handing over into the safe state.
constexpr double kMaxTilt = config::kJump.max_tilt;
}  // namespace

const char* toString(StartupState s) {
  switch (s) {
    case StartupState::kIdle: return "idle";
    case StartupState::kEnterMotorMode: return "enter motor mode";
    case StartupState::kHold: return "zero-torque hold";
    case StartupState::kStandUp: return "stand up";
    case StartupState::kSettle: return "settle";
    case StartupState::kDone: return "done";
    case StartupState::kFault: return "fault";
  }
  return "?";
}

StartupSequence::StartupSequence(const config::StartupParams& p, const config::JointLimits& lim)
    : p_(p), lim_(lim) {
  fault_text_[0] = '\0';
  for (int j = 0; j < kNumJoints; ++j) q_stand_[j] = config::kStandJoint[j % kJointsPerLeg];
  for (int j = 0; j < kNumJoints; ++j) q_fold_[j] = p_.fold_joint[j % kJointsPerLeg];
  for (int b = 0; b < config::kNumCanBuses; ++b) bus_count_[b] = 0;
  for (int j = 0; j < kNumJoints; ++j) {
    const int b = config::kCanMap.joint[j].bus;
    if (b >= 0 && b < config::kNumCanBuses) bus_joint_[b][bus_count_[b]++] = j;
  }
  start();
  state_ = StartupState::kIdle;
}

void StartupSequence::start() {
  for (int b = 0; b < config::kNumCanBuses; ++b) {
    bus_next_[b] = 0;
    bus_next_tick_[b] = INT64_MIN;
  }
  for (int64_t& t : enter_tick_) t = -1;
  fault_ = StartupFault::kNone;
  fault_joint_ = -1;
  fault_text_[0] = '\0';
  state_ = StartupState::kEnterMotorMode;
  first_tick_ = true;
}

void StartupSequence::enter(StartupState s, int64_t tick) {
  state_ = s;
  state_tick_ = tick;
}

void StartupSequence::fail(StartupFault f, int joint, int64_t tick, const char* what) {
  fault_ = f;
  fault_joint_ = joint;
  if (joint < 0 || joint >= kNumJoints) {
    std::snprintf(fault_text_, sizeof(fault_text_), "IMU (bus %d): %s", config::kImuCan.bus, what);
  } else {
    const config::JointCanMap& jm = config::kCanMap.joint[joint];
    std::snprintf(fault_text_, sizeof(fault_text_), "%s (bus %d, motor id %u): %s", actuator::jointName(joint),
                  jm.bus, jm.motor_id, what);
  }
  enter(StartupState::kFault, tick);
}

// Every motor whose enter frame went out must have answered within the
// timeout of that frame, and must keep answering.
bool StartupSequence::checkReplies(const IoHealth& h) {
  for (int j = 0; j < kNumJoints; ++j) {
    if (enter_tick_[j] < 0) continue;
    const bool answered = h.last_reply_tick[j] > enter_tick_[j];
    const int64_t since = answered ? h.last_reply_tick[j] : enter_tick_[j];
    const int limit = answered ? p_.lost_timeout_ticks : p_.reply_timeout_ticks;
    if (h.tick - since > limit) {
      char what[80];
      if (answered)
        std::snprintf(what, sizeof(what), "replies stopped (none for %d ticks)", p_.lost_timeout_ticks);
      else
        std::snprintf(what, sizeof(what), "no reply within %d ticks of its enter-motor-mode frame",
                      p_.reply_timeout_ticks);
      fail(StartupFault::kNoReply, j, h.tick, what);
      return false;
    }
  }
  return true;
}

// The IMU's trunk tilt: the body z axis against the world's vertical,
// cos(tilt) = R(2,2) of the orientation.
bool StartupSequence::checkUpright(const SensorData& s, int64_t tick) {
  const Quat q = s.imu.orientation.normalized();
  const double up_z = 1.0 - 2.0 * (q.x() * q.x() + q.y() * q.y());
  if (up_z >= std::cos(kMaxTilt)) return true;
  constexpr double kDeg = 57.29577951308232;
  char what[96];
  std::snprintf(what, sizeof(what), "trunk tilted %.0f deg (limit %.0f): not upright, cannot stand up",
                std::acos(std::fmax(-1.0, std::fmin(1.0, up_z))) * kDeg, kMaxTilt * kDeg);
  fail(StartupFault::kNotUpright, -1, tick, what);
  return false;
}

void StartupSequence::zeroCommand() {
  out_.send_command = true;
  for (JointCommand& c : out_.command.joint) c = JointCommand{};
}

void StartupSequence::pdCommand(const Vec12& q_ref, const Vec12& qd_ref) {
  out_.send_command = true;
  for (int j = 0; j < kNumJoints; ++j) {
    JointCommand& c = out_.command.joint[j];
    c.q_ref = q_ref[j];
    c.qd_ref = qd_ref[j];
    c.kp = p_.standup_kp;
    c.kd = p_.standup_kd;
    c.tau_ff = 0.0;
  }
}

void StartupSequence::standUpCommand(int64_t t) {
  // Two minimum-jerk segments, each at rest at both ends: the measured
  // posture -> the fold (fold_ticks), the fold -> standing (the rest).
  const int64_t k = t - state_tick_;
  const bool folding = k < p_.fold_ticks;
  const int64_t seg_ticks = folding ? p_.fold_ticks : p_.standup_ticks - p_.fold_ticks;
  const int64_t seg_k = folding ? k : k - p_.fold_ticks;
  const double u = std::fmin(1.0, double(seg_k) / double(seg_ticks));
  const double sm = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
  const double dsm = 30.0 * u * u * (1.0 - u) * (1.0 - u) / (double(seg_ticks) * p_.tick_period);
  const Vec12& from = folding ? q0_ : q_fold_;
  const Vec12& to = folding ? q_fold_ : q_stand_;
  const Vec12 dq = to - from;
  pdCommand(from + sm * dq, dsm * dq);
  if (!folding && u >= 1.0) enter(StartupState::kSettle, t);
}

const StartupOutput& StartupSequence::tick(const IoHealth& h, const SensorData& s) {
  out_.n_enter = 0;
  out_.send_command = false;
  const int64_t t = h.tick;
  if (first_tick_ && state_ == StartupState::kEnterMotorMode) {
    first_tick_ = false;
    state_tick_ = t;
  }
  if (state_ != StartupState::kIdle && state_ != StartupState::kFault) checkReplies(h);

  switch (state_) {
    case StartupState::kIdle: break;
    case StartupState::kEnterMotorMode: {
      bool all_entered = true, all_replied = true;
      for (int b = 0; b < config::kNumCanBuses; ++b) {
        if (bus_next_[b] < bus_count_[b] && t >= bus_next_tick_[b]) {
          const int j = bus_joint_[b][bus_next_[b]++];
          out_.enter_joint[out_.n_enter++] = j;
          enter_tick_[j] = t;
          bus_next_tick_[b] = t + p_.enter_spacing_ticks;
        }
        if (bus_next_[b] < bus_count_[b]) all_entered = false;
      }
      for (int j = 0; j < kNumJoints; ++j)
        if (enter_tick_[j] < 0 || h.last_reply_tick[j] <= enter_tick_[j]) all_replied = false;
      zeroCommand();
      if (all_entered && all_replied) enter(StartupState::kHold, t);
      break;
    }
    case StartupState::kHold:
      zeroCommand();
      if (t - state_tick_ >= p_.hold_ticks) {
        q0_ = s.joints.q;
        for (int j = 0; j < kNumJoints; ++j) {
          const int k = j % kJointsPerLeg;
          if (!(q0_[j] >= lim_.q_min[k] - kPostureMargin && q0_[j] <= lim_.q_max[k] + kPostureMargin)) {
            char what[96];
            std::snprintf(what, sizeof(what), "initial angle %.3f rad outside [%.2f, %.2f] (+-%.2f)", q0_[j],
                          lim_.q_min[k], lim_.q_max[k], kPostureMargin);
            fail(StartupFault::kPostureOutOfRange, j, t, what);
            break;
          }
        }
        if (state_ == StartupState::kHold &&
            (h.last_imu_tick < 0 || t - h.last_imu_tick > p_.lost_timeout_ticks)) {
          char what[80];
          std::snprintf(what, sizeof(what), "no IMU sample within %d ticks before the stand-up", p_.lost_timeout_ticks);
          fail(StartupFault::kNoImu, -1, t, what);
        }
        if (state_ == StartupState::kHold) checkUpright(s, t);
        if (state_ == StartupState::kHold) {
          enter(StartupState::kStandUp, t);
          standUpCommand(t);  // the stand-up starts in this tick, at u = 0
        }
      }
      break;
    case StartupState::kStandUp: standUpCommand(t); break;
    case StartupState::kSettle:
      pdCommand(q_stand_, Vec12::Zero());
      if (t - state_tick_ >= p_.settle_ticks) {
        int worst = -1;
        for (int j = 0; j < kNumJoints && worst < 0; ++j)
          if (!(std::fabs(s.joints.q[j] - q_stand_[j]) <= p_.done_max_error &&
                std::fabs(s.joints.qd[j]) <= p_.done_max_speed))
            worst = j;
        if (worst >= 0) {
          char what[96];
          std::snprintf(what, sizeof(what), "not settled: q %.3f (stand %.3f), qd %.3f rad/s", s.joints.q[worst],
                        q_stand_[worst], s.joints.qd[worst]);
          fail(StartupFault::kNotSettled, worst, t, what);
        } else if (checkUpright(s, t)) {
          enter(StartupState::kDone, t);
        }
      }
      break;
    case StartupState::kDone: pdCommand(q_stand_, Vec12::Zero()); break;
    case StartupState::kFault: break;
  }
  if (state_ == StartupState::kFault) {
    out_.n_enter = 0;
    out_.send_command = true;
    for (int j = 0; j < kNumJoints; ++j) {
      JointCommand c;
      c.kd = config::kSafety.safe_kd;  // the damped safe state, as the supervisor sends it
      const int k = j % kJointsPerLeg;
      c.q_ref = std::fmin(std::fmax(0.0, lim_.q_min[k]), lim_.q_max[k]);
      out_.command.joint[j] = c;
    }
  }
  return out_;
}

}  // namespace omnileap::fw
