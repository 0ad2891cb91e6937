#include "labmm/drivers/ur/calibrated_arm_model.hpp"

namespace labmm::drivers::ur {

core::robot::ArmModel calibrated_arm_model(const core::robot::ArmModel& nominal,
                                           const primary::KinematicsInfo& k) {
  const auto cal = core::robot::calibration_from_reported(nominal, k.dh_theta_rad, k.dh_a_m,
                                                          k.dh_d_m, k.dh_alpha_rad);
  return core::robot::calibrated_model(nominal, cal);
}

}  // namespace labmm::drivers::ur
