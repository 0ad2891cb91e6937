#pragma once
// UR5e link frames for the planners' tests, from the published DH table (standard DH:
// Rz(θ)·Tz(d)·Tx(a)·Rx(α)). Stands in for core/robot's fk_all_links until that lands on main.
#include <cmath>

#include "labmm/planners/collision/link_frame_source.hpp"

namespace labmm::planners::test {

class Ur5eTestFrames final : public collision::LinkFrameSource {
 public:
  void link_frames(const collision::JointVector& q, collision::LinkFrames& f) const override {
    static constexpr double kA[6] = {0.0, -0.425, -0.3922, 0.0, 0.0, 0.0};
    static constexpr double kD[6] = {0.1625, 0.0, 0.0, 0.1333, 0.0997, 0.0996};
    static constexpr double kAlpha[6] = {1.5707963267948966, 0.0, 0.0, 1.5707963267948966,
                                         -1.5707963267948966, 0.0};
    f[0] = Eigen::Isometry3d::Identity();
    for (int i = 0; i < 6; ++i) {
      const double ct = std::cos(q[i]);
      const double st = std::sin(q[i]);
      const double ca = std::cos(kAlpha[i]);
      const double sa = std::sin(kAlpha[i]);
      Eigen::Matrix4d m;
      m << ct, -st * ca, st * sa, kA[i] * ct, st, ct * ca, -ct * sa, kA[i] * st, 0.0, sa, ca,
          kD[i], 0.0, 0.0, 0.0, 1.0;
      f[static_cast<std::size_t>(i + 1)] = f[static_cast<std::size_t>(i)] * Eigen::Isometry3d(m);
    }
  }
};

}  // namespace labmm::planners::test
