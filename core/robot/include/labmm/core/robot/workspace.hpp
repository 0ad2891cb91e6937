#pragma once
// Workspace analysis (offline: these functions allocate their grids, they are not for cyclic
// tasks).
//
// reachable_volume(): Monte-Carlo over the joint space. N configurations drawn uniformly within
// the limits put the flange somewhere; the occupied voxels of two grids (h and 2h) give two
// estimates, V(h) = V0 + c·h to first order (boundary voxels count whole), so 2·V(h) - V(2h) is the
// extrapolated volume. The samples must be dense enough that interior voxels are hit
// (docs/robot.md has the convergence figures).
//
// reachability_map(): per voxel of a grid, the fraction of K seeded random orientations for which
// the flange can reach the voxel centre (analytic IK has at least one branch).
#include <cstdint>
#include <vector>

#include "labmm/core/robot/dh_model.hpp"

namespace labmm::core::robot {

struct WorkspaceVolume {
  double volume_m3 = 0.0;         // extrapolated 2·V(h) - V(2h)
  double volume_fine_m3 = 0.0;    // V(h)
  double volume_coarse_m3 = 0.0;  // V(2h)
  double voxel_m = 0.0;           // h
  double max_reach_m = 0.0;       // largest flange distance from the shoulder point (0, 0, d1)
  std::uint64_t samples = 0;
};

WorkspaceVolume reachable_volume(const ArmModel& model, std::uint64_t samples, std::uint64_t seed,
                                 double voxel_m = 0.02);

// A cubic grid centred on the shoulder point (0, 0, d1), n voxels of edge voxel_m per axis.
struct ReachabilityMap {
  int n = 0;
  double voxel_m = 0.0;
  double origin_m[3] = {0.0, 0.0, 0.0};  // centre of voxel (0, 0, 0)
  int orientations = 0;
  std::vector<float> fraction;  // index (iz * n + iy) * n + ix

  float at(int ix, int iy, int iz) const {
    return fraction[static_cast<std::size_t>((iz * n + iy) * n + ix)];
  }
  // Σ h³ over voxels with fraction > threshold.
  double volume_above(float threshold) const;
};

ReachabilityMap reachability_map(const ArmModel& model, double half_extent_m, double voxel_m,
                                 int orientations, std::uint64_t seed);

}  // namespace labmm::core::robot
