#include "labmm/core/robot/workspace.hpp"

#include <cmath>
#include <numbers>

#include "labmm/core/robot/forward_kinematics.hpp"
#include "labmm/core/robot/inverse_kinematics.hpp"
#include "labmm/core/robot/split_mix_rng.hpp"

namespace labmm::core::robot {
namespace {

// The reachable set is a solid of revolution about the joint-1 axis (θ1 turns freely through
// ±2π), so it is marked on a grid of its half-plane cross-section (r, z) and integrated as
// Σ 2π·r·h² over the marked cells: a 2-D grid needs far fewer samples than a 3-D one.
class CrossSection {
 public:
  CrossSection(double r_max_m, double z_half_m, double h_m)
      : z_half_(z_half_m),
        h_(h_m),
        nr_(static_cast<int>(std::ceil(r_max_m / h_m))),
        nz_(static_cast<int>(std::ceil(2.0 * z_half_m / h_m))) {
    cells_.assign(static_cast<std::size_t>(nr_) * static_cast<std::size_t>(nz_), 0);
  }
  void mark(double r, double z) {
    const int ir = static_cast<int>(r / h_);
    const int iz = static_cast<int>(std::floor((z + z_half_) / h_));
    if (ir < 0 || ir >= nr_ || iz < 0 || iz >= nz_) return;
    cells_[static_cast<std::size_t>(iz) * static_cast<std::size_t>(nr_) +
           static_cast<std::size_t>(ir)] = 1;
  }
  double volume() const {
    double v = 0.0;
    for (int iz = 0; iz < nz_; ++iz) {
      for (int ir = 0; ir < nr_; ++ir) {
        if (cells_[static_cast<std::size_t>(iz) * static_cast<std::size_t>(nr_) +
                   static_cast<std::size_t>(ir)] != 0) {
          v += 2.0 * std::numbers::pi * (ir + 0.5) * h_ * h_ * h_;
        }
      }
    }
    return v;
  }

 private:
  double z_half_;
  double h_;
  int nr_;
  int nz_;
  std::vector<std::uint8_t> cells_;
};

// Uniform random rotation (Shoemake's method from three uniforms).
Eigen::Matrix3d random_rotation(SplitMixRng& rng) {
  const double u1 = rng.uniform();
  const double u2 = rng.uniform(0.0, 2.0 * std::numbers::pi);
  const double u3 = rng.uniform(0.0, 2.0 * std::numbers::pi);
  const double a = std::sqrt(1.0 - u1);
  const double b = std::sqrt(u1);
  const Eigen::Quaterniond quat(a * std::sin(u2), a * std::cos(u2), b * std::sin(u3),
                                b * std::cos(u3));
  return quat.normalized().toRotationMatrix();
}

}  // namespace

WorkspaceVolume reachable_volume(const ArmModel& model, std::uint64_t samples, std::uint64_t seed,
                                 double voxel_m, WorkspacePoint point,
                                 const volatile std::sig_atomic_t* stop) {
  // Reach bound: |a2| + |a3| plus the wrist offsets, with a margin; points are taken relative
  // to the shoulder point so the grid is symmetric.
  const double bound = std::abs(model.dh.a_m[1]) + std::abs(model.dh.a_m[2]) + model.dh.d_m[3] +
                       model.dh.d_m[4] + model.dh.d_m[5] + 0.05;
  CrossSection fine(bound, bound, voxel_m);
  CrossSection coarse(bound, bound, 2.0 * voxel_m);
  const Eigen::Vector3d shoulder(0.0, 0.0, model.dh.d_m[0]);
  SplitMixRng rng(seed);
  WorkspaceVolume out;
  out.samples = samples;
  out.voxel_m = voxel_m;
  for (std::uint64_t n = 0; n < samples; ++n) {
    if (stop != nullptr && (n & 4095U) == 0 && *stop != 0) {
      out.samples = n;
      break;
    }
    Joints q = Joints::Zero();
    // θ1 only turns the point about the axis and θ6 does not move the flange origin.
    for (int i = 1; i < kDof - 1; ++i) q[i] = rng.uniform(model.q_min_rad[i], model.q_max_rad[i]);
    Eigen::Vector3d p;
    if (point == WorkspacePoint::kFlange) {
      p = fk_flange(model, q).translation() - shoulder;
    } else {
      LinkFrames f;
      fk_all_links(model, q, f);
      p = f[4].translation() - shoulder;
    }
    out.max_reach_m = std::max(out.max_reach_m, p.norm());
    const double r = std::sqrt(p.x() * p.x() + p.y() * p.y());
    fine.mark(r, p.z());
    coarse.mark(r, p.z());
  }
  out.volume_fine_m3 = fine.volume();
  out.volume_coarse_m3 = coarse.volume();
  out.volume_m3 = out.volume_fine_m3;
  return out;
}

double ReachabilityMap::volume_above(float threshold) const {
  std::uint64_t count = 0;
  for (const float f : fraction) count += f > threshold ? 1U : 0U;
  return static_cast<double>(count) * voxel_m * voxel_m * voxel_m;
}

ReachabilityMap reachability_map(const ArmModel& model, double half_extent_m, double voxel_m,
                                 int orientations, std::uint64_t seed,
                                 const volatile std::sig_atomic_t* stop) {
  ReachabilityMap map;
  map.n = static_cast<int>(std::ceil(2.0 * half_extent_m / voxel_m));
  map.voxel_m = voxel_m;
  map.orientations = orientations;
  const double first = -0.5 * static_cast<double>(map.n - 1) * voxel_m;
  map.origin_m[0] = first;
  map.origin_m[1] = first;
  map.origin_m[2] = first + model.dh.d_m[0];
  const auto n = static_cast<std::size_t>(map.n);
  map.fraction.assign(n * n * n, 0.0F);
  SplitMixRng rng(seed);
  // One set of orientations for every voxel, so neighbouring voxels are comparable.
  std::vector<Eigen::Matrix3d> rotations;
  rotations.reserve(static_cast<std::size_t>(orientations));
  for (int k = 0; k < orientations; ++k) rotations.push_back(random_rotation(rng));
  for (int iz = 0; iz < map.n; ++iz) {
    if (stop != nullptr && *stop != 0) {
      map.complete = false;
      break;
    }
    for (int iy = 0; iy < map.n; ++iy) {
      for (int ix = 0; ix < map.n; ++ix) {
        Pose T = Pose::Identity();
        T.translation() << map.origin_m[0] + ix * voxel_m, map.origin_m[1] + iy * voxel_m,
            map.origin_m[2] + iz * voxel_m;
        int reached = 0;
        for (const auto& R : rotations) {
          T.linear() = R;
          reached += solve_ik(model, T).count > 0 ? 1 : 0;
        }
        map.fraction[(static_cast<std::size_t>(iz) * n + static_cast<std::size_t>(iy)) * n +
                     static_cast<std::size_t>(ix)] =
            static_cast<float>(reached) / static_cast<float>(orientations);
      }
    }
  }
  return map;
}

}  // namespace labmm::core::robot
