// Public MIT Mini Cheetah values (mit-biomimetics/Cheetah-Software,
// common/include/Dynamics/MiniCheetah.h and robot/src/rt/rt_spi.cpp) and the
// paper's Table I. Every robot config starts from these and overrides what
// differs on its robot.
#pragma once

#include "common/config_types.hpp"

namespace omnileap::config::mini_cheetah {

inline constexpr Robot kRobot{
    "Mini Cheetah",
    // body: 3.3 kg, inertia diag(11253, 36203, 42673)e-6 about its CoM at the origin
    {3.3, {0.0, 0.0, 0.0}, {{{11253e-6, 0, 0}, {0, 36203e-6, 0}, {0, 0, 42673e-6}}}},
    // abad link (left): CoM (0, 0.036, 0)
    {0.54, {0.0, 0.036, 0.0}, {{{381e-6, 58e-6, 0.45e-6}, {58e-6, 560e-6, 0.95e-6}, {0.45e-6, 0.95e-6, 444e-6}}}},
    // hip link (left): CoM (0, 0.016, -0.02). Cheetah-Software's I_zz = 408e-6
    // is not physical: the principal moments of the x-y block are 1790.8 and
    // 2295.2 (e-6), and 1790.8 + 408 < 2295.2 breaks the triangle inequality.
    // 510e-6 is the smallest round value that makes the tensor physical
    // (1790.8 + 510 >= 2295.2); tests/unit/config checks every link.
    {0.634, {0.0, 0.016, -0.02}, {{{1983e-6, 245e-6, 13e-6}, {245e-6, 2103e-6, 1.5e-6}, {13e-6, 1.5e-6, 510e-6}}}},
    // knee link: CoM (0, 0, -0.061), I = RY(pi/2) diag(6, 248, 245)e-6 RY^T = diag(245, 248, 6)e-6
    {0.064, {0.0, 0.0, -0.061}, {{{245e-6, 0, 0}, {0, 248e-6, 0}, {0, 0, 6e-6}}}},
    // rotors: 0.055 kg, diag(33, 33, 63)e-6 about the spin axis z
    {0.055, {{{33e-6, 0, 0}, {0, 33e-6, 0}, {0, 0, 63e-6}}},
     {0.125, 0.049, 0.0}, {0.0, 0.04, 0.0}, {0.0, 0.0, 0.0}},
    // legs: abad 0.062, hip 0.209, knee 0.195, knee y offset 0.004; abad at (0.19, 0.049, 0)
    {0.062, 0.209, 0.195, 0.004, {0.19, 0.049, 0.0}, 0.0},
    // actuators: gear 6/6/9.33, KT 0.05, R 0.173, 24 V, 3 N m motor torque,
    // damping 0.01 N m s/rad, dry friction 0.2 N m (Cheetah-Software sim)
    {{6.0, 6.0, 9.33}, 0.05, 0.173, 24.0, 3.0, 0.01, 0.2},
    // joint limits: torque 17/17/26 N m (rt_spi.cpp max_torque); positions
    // from the SPIne soft stops (abad +-1.5, hip +-5.0) and the knee range
    // (K_LIM 0.2..7.7 is for the motor side; the joint itself folds 0.2..2.8).
    {{17.0, 17.0, 26.0}, {-1.5, -5.0, 0.2}, {1.5, 5.0, 2.8}, {40.0, 40.0, 40.0}},
    9.81,
};

// Whole-robot mass (body + 4 legs + 12 rotors) and the paper's SRB inertia.
inline constexpr double kTotalMass =
    kRobot.body.mass + kNumLegs * (kRobot.abad.mass + kRobot.hip.mass + kRobot.knee.mass) +
    kNumJoints * kRobot.rotor.mass;

inline constexpr SrbModel kSrb{kTotalMass, {0.07, 0.26, 0.242}};

// Table I, verbatim.
inline constexpr TakeoffRanges kTakeoff{
    {-0.15, -0.10, -0.05}, {0.15, 0.10, 0.05},
    {-0.30, -0.16, 1.5},   {0.30, 0.16, 3.5},
    {-20.0, -20.0, 10.0},  {20.0, 20.0, 40.0},
};

inline constexpr VmcParams kVmc{
    0.5,
    {1.0, 1.0, 10.0, 20.0, 10.0, 25.0},
    {5e-5, 50e-5, 2e-5},
    {1070.0, 1070.0, 1070.0},
    {12.0, 12.0, 10.0},
    {800.0, 800.0, 800.0},
    {20.0, 10.0, 20.0},
    5.0,
    250.0,
    {0.0, 0.0, 0.0},
    {15.0, 15.0, 15.0},
};

// Ben Katz motor controller defaults (motorcontrol user_config.h, SPIne).
inline constexpr ActuatorProtocol kProtocol{
    -12.5, 12.5, -65.0, 65.0, 0.0, 500.0, 0.0, 5.0, -18.0, 18.0, 0.0, 40.0, 0u,
};

// 4 buses (one per leg) x motor IDs 1, 2, 3 (abad, hip, knee). The motors'
// own zero is the joint zero here (set with the 0xFE frame in that pose), so
// direction +1, offset 0, extra ratio 1; a robot whose motors were zeroed
// elsewhere sets its offsets and signs in its own config.
inline constexpr CanMap kCanMap{
    {
        {0, 1, 1.0, 0.0, 1.0}, {0, 2, 1.0, 0.0, 1.0}, {0, 3, 1.0, 0.0, 1.0},
        {1, 1, 1.0, 0.0, 1.0}, {1, 2, 1.0, 0.0, 1.0}, {1, 3, 1.0, 0.0, 1.0},
        {2, 1, 1.0, 0.0, 1.0}, {2, 2, 1.0, 0.0, 1.0}, {2, 3, 1.0, 0.0, 1.0},
        {3, 1, 1.0, 0.0, 1.0}, {3, 2, 1.0, 0.0, 1.0}, {3, 3, 1.0, 0.0, 1.0},
    },
    {"can0", "can1", "can2", "can3"},
};

// Standing posture (abad, hip, knee) used by PREPARE/STAND and the flight
// phase's nominal landing posture; body height about 0.28 m.
inline constexpr double kStandJoint[kJointsPerLeg] = {0.0, -0.8, 1.6};

}  // namespace omnileap::config::mini_cheetah
