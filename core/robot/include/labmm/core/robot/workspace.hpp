#pragma once
// Workspace analysis (offline: these functions allocate their grids, they are not for cyclic
// tasks).
//
// reachable_volume(): Monte-Carlo over the joint space. The set of flange positions is a solid
// of revolution about the joint-1 axis (θ1 spans ±2π), so N samples of θ2..θ5 drawn uniformly
// within the limits mark cells of edge h on its (r, z) cross-section, and V = Σ 2π·r·h² over the
// marked cells. Boundary cells count whole (V(h) overestimates by about half a cell of the
// surface) and unsampled interior cells are missed (underestimates when N is small): V(h) and
// V(2h) are both reported so a caller can see whether they agree (docs/robot.md has the
// convergence figures).
//
// reachability_map(): per voxel of a grid, the fraction of K seeded random orientations for which
// the flange can reach the voxel centre (analytic IK has at least one branch).
//
// Both take an optional stop flag (a signal handler's): when it becomes non-zero they return what
// they have, reachable_volume with `samples` the number actually drawn, reachability_map with
// `complete` false and the voxels not reached yet at 0.
#include <csignal>
#include <cstdint>
#include <vector>

#include "labmm/core/robot/dh_model.hpp"

namespace labmm::core::robot {

struct WorkspaceVolume {
  double volume_m3 = 0.0;         // V(h)
  double volume_fine_m3 = 0.0;    // V(h)
  double volume_coarse_m3 = 0.0;  // V(2h)
  double voxel_m = 0.0;           // h
  double max_reach_m = 0.0;       // largest distance of the point from the shoulder (0, 0, d1)
  std::uint64_t samples = 0;      // drawn (fewer than asked when stopped)
};

// The point whose reachable set is measured: the flange origin, or the wrist centre (joint 4's
// origin, where the forearm ends; the set the source paper's 2.27 m³ corresponds to).
enum class WorkspacePoint : std::uint8_t { kFlange, kWrist };

WorkspaceVolume reachable_volume(const ArmModel& model, std::uint64_t samples, std::uint64_t seed,
                                 double voxel_m = 0.005,
                                 WorkspacePoint point = WorkspacePoint::kFlange,
                                 const volatile std::sig_atomic_t* stop = nullptr);

// A cubic grid centred on the shoulder point (0, 0, d1), n voxels of edge voxel_m per axis.
struct ReachabilityMap {
  int n = 0;
  double voxel_m = 0.0;
  double origin_m[3] = {0.0, 0.0, 0.0};  // centre of voxel (0, 0, 0)
  int orientations = 0;
  std::vector<float> fraction;  // index (iz * n + iy) * n + ix
  bool complete = true;         // false: stopped before every voxel was computed

  float at(int ix, int iy, int iz) const {
    return fraction[static_cast<std::size_t>((iz * n + iy) * n + ix)];
  }
  // Σ h³ over voxels with fraction > threshold.
  double volume_above(float threshold) const;
};

ReachabilityMap reachability_map(const ArmModel& model, double half_extent_m, double voxel_m,
                                 int orientations, std::uint64_t seed,
                                 const volatile std::sig_atomic_t* stop = nullptr);

}  // namespace labmm::core::robot
