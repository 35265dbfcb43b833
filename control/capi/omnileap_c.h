/* omnileap C interface: drive the jump controller from any simulator
 * (MuJoCo, Gazebo, Isaac, your own) or robot bridge, once every 1 ms.
 *
 * Link build/lib/libomnileap.a (C++17 inside: link with g++ or add -lstdc++ -lm).
 * No heap: the caller provides the controller's storage (omnileap_storage_size()
 * bytes aligned to omnileap_storage_align()), e.g. a static buffer.
 *
 * Conventions (the same as on the robot's CAN bus):
 *  - Joint order: index = 3 * leg + joint; legs 0 FR, 1 FL, 2 RR, 3 RL;
 *    joints 0 abad, 1 hip, 2 knee.
 *  - Joint zero: leg straight down. Signs: abad turns about the body +x axis;
 *    hip and knee turn about the body -y axis, so a positive hip angle swings
 *    the foot forward and a positive knee angle folds the lower leg forward.
 *    Standing is (abad, hip, knee) = (0, -0.8, 1.6) rad, body ~0.28 m high.
 *  - Frames: world x forward, y left, z up, gravity (0, 0, -9.81). Body frame
 *    at the centre of the four abad joints, x forward, y left, z up.
 *  - IMU: quat_wxyz rotates body vectors into the world (v_w = q v_b q*);
 *    gyro in rad/s in the body frame; accel = specific force in the body
 *    frame in m/s^2 (reads +9.81 on z when level and at rest).
 *  - Units SI: rad, rad/s, N m, s. tau is the measured joint torque.
 *  - Command per joint, as the Mini Cheetah motor controller runs it:
 *    tau = kp (q_ref - q) + kd (qd_ref - qd) + tau_ff, with tau_ff clamped to
 *    the configured joint torque limit and never NaN.
 *
 * What the controller assumes of the plant (a simulator must model these,
 * or knowingly differ; tools/omnileap-mujoco is a plant built to them):
 *  - Robot: the build's config (linker-free-config/<CONFIG>/): link masses,
 *    inertias and lengths, rotors (mass on the carrying link, spin inertia x
 *    gear ratio^2 as joint armature), joint damping and dry friction.
 *  - Motor law: the command above evaluated by the motor board far faster
 *    than 1 kHz (every physics step), on the current q and qd, then limited
 *    to the joint torque limit and by the battery torque-speed curve
 *    (hil/sim/actuator_model.hpp). Between two ticks the last command holds.
 *  - Feet: the foot point is the kinematic point knee_link below the knee
 *    (0.195 m for mini_cheetah), the centre of a foot sphere of the config's
 *    foot_radius. The controller's kinematics, force Jacobians and leg
 *    odometry use the foot point and assume it stays still on the ground
 *    while in stance (a point foot: foot_radius 0 in mini_cheetah). A plant
 *    with a sphere of radius r rolls that point forward by r x the shank's
 *    turn during the push; MuJoCo with r = 0.02 m shows what that costs.
 *  - Ground: flat and horizontal; the controller's world has z = 0 at the
 *    stance foot points (the sphere centres, foot_radius above the floor);
 *    friction coefficient >= 0.5 (the force distribution's cone).
 *  - Stand height: in STAND the body origin is held config stand_height
 *    (0.27 m for mini_cheetah) above the foot points, i.e. stand_height +
 *    foot_radius above the ground; the posture (0, -0.8, 1.6) at which
 *    omnileap_reset is usually called puts it 0.2815 m above them.
 *  - tau: the measured joint torque is the motor's output (what its current
 *    sensor reports after the limits), without joint friction.
 *  - IMU: at the body origin, axes of the body frame. quat_wxyz as above
 *    (unit, w first); gyro = body angular velocity in the body frame, rad/s;
 *    accel = specific force a - g in the body frame, m/s^2 (MuJoCo's
 *    framequat, gyro and accelerometer sensors at a site at the body origin
 *    are exactly these). Encoders q, qd in the joint convention above.
 *  - Jump commands are accepted only in STAND; a distance up to
 *    omnileap_reach(direction) is met without clamping.
 */
#ifndef OMNILEAP_C_H
#define OMNILEAP_C_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define OMNILEAP_NUM_JOINTS 12

typedef struct {
  double time;                       /* s, monotonic */
  double q[OMNILEAP_NUM_JOINTS];     /* rad */
  double qd[OMNILEAP_NUM_JOINTS];    /* rad/s */
  double tau[OMNILEAP_NUM_JOINTS];   /* N m, measured */
  double quat_wxyz[4];
  double gyro[3];
  double accel[3];
} omnileap_sensors;

typedef struct {
  double q_ref, qd_ref, kp, kd, tau_ff;
} omnileap_joint_command;

typedef struct {
  omnileap_joint_command joint[OMNILEAP_NUM_JOINTS];
} omnileap_command;

enum {
  OMNILEAP_PHASE_STAND = 0,
  OMNILEAP_PHASE_PREPARE = 1,
  OMNILEAP_PHASE_PUSH = 2,
  OMNILEAP_PHASE_FLIGHT = 3,
  OMNILEAP_PHASE_LANDING = 4,
  OMNILEAP_PHASE_SAFE = 5
};

typedef struct {
  int phase;            /* OMNILEAP_PHASE_* */
  int safe_reason;      /* 0 = none; see omnileap_safe_reason_name() */
  int command_clamped;  /* the last jump command was clamped into Table I's box */
  int jumps_started;
  int jumps_landed;
  double p_est[3];      /* estimated body position, world, m */
  double v_est[3];      /* estimated body velocity, world, m/s */
} omnileap_status;

typedef struct omnileap_controller omnileap_controller;

size_t omnileap_storage_size(void);
size_t omnileap_storage_align(void);
/* Builds a controller in the caller's storage; NULL if too small or misaligned. */
omnileap_controller* omnileap_create(void* storage, size_t size);
/* Starts standing at the current pose, body at (x, y) of the world; leaves SAFE. */
void omnileap_reset(omnileap_controller* c, const omnileap_sensors* s, double x, double y);
/* A jump: direction (rad, 0 = forward, body frame), distance (m), yaw (rad).
 * Returns 1 when accepted (only while standing), 0 otherwise. */
int omnileap_jump(omnileap_controller* c, double direction_rad, double distance_m, double yaw_rad);
/* The furthest landing distance (m) the controller accepts in a direction
 * (rad, body frame), and the largest |yaw| (rad): the exact values its
 * command mapping clamps against, so a command of exactly
 * omnileap_reach(direction) is not clamped (status.command_clamped stays 0);
 * a longer one is clamped to it and flagged. Reach = push + take-off speed x
 * (flight time + settling), each along the direction within Table I's box;
 * mini_cheetah: 0.272 m forward/back, 0.165 m left/right, 0.233 m on the
 * 45 deg diagonals; yaw up to 36.6 deg. */
double omnileap_reach(double direction_rad);
double omnileap_max_yaw(double direction_rad);
/* One 1 ms tick: sensors in, actuator command out. Returns the phase. */
int omnileap_tick(omnileap_controller* c, const omnileap_sensors* s, omnileap_command* out);
void omnileap_get_status(const omnileap_controller* c, omnileap_status* out);
const char* omnileap_phase_name(int phase);
const char* omnileap_safe_reason_name(int reason);

#ifdef __cplusplus
}
#endif

#endif /* OMNILEAP_C_H */
