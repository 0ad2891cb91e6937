#pragma once
// The arm's calibrated kinematic model from what the controller reports on the primary
// interface (KinematicsInfo: the corrected DH table), for core/robot's FK and calibrated IK.
#include "labmm/core/robot/calibrated_model.hpp"
#include "labmm/drivers/ur/primary_codec.hpp"

namespace labmm::drivers::ur {

// nominal + (reported - nominal). Call at init, when PrimaryClient::has_kinematics().
core::robot::ArmModel calibrated_arm_model(const core::robot::ArmModel& nominal,
                                           const primary::KinematicsInfo& k);

}  // namespace labmm::drivers::ur
