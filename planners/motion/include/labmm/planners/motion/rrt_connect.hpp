#pragma once
// RRT-Connect (Kuffner & LaValle 2000) in joint space: a tree from the start and one from all
// goals, each iteration extends one towards a random sample and greedily connects the other to
// the new state, then they swap roles. Before any sampling it tries the straight motion to each
// goal (nearest first): in an open scene that is the whole answer.
//
// Bounded slices: start() checks the request, step(n) runs at most n expansions, so the planning
// task can call it every frame. Storage is reserved in start(): step() does not allocate.
#include <cstdint>
#include <vector>

#include "labmm/planners/motion/motion_validator.hpp"
#include "labmm/planners/motion/planner_types.hpp"
#include "labmm/planners/motion/rng.hpp"

namespace labmm::planners::motion {

struct RrtConnectConfig {
  double step_rad = 1.5;  // longest tree edge (Euclidean, rad); 1.0-2.5 measure alike here
  std::uint64_t max_expansions = 20000;  // the budget
  std::uint64_t max_nodes = 20000;       // per tree
  int direct_goal_attempts = 4;          // straight motions tried before sampling
};

class RrtConnect {
 public:
  RrtConnect(MotionValidator& motions, const JointLimits& limits, RrtConnectConfig config = {});

  PlannerStatus start(const PlanRequest& request, std::uint64_t seed);
  PlannerStatus step(std::uint64_t expansions);
  PlannerStatus status() const { return status_; }

  // The solution, start first (valid when status() is kSolved).
  const Path& path() const { return path_; }
  // Index into the request's goals of the goal the path ends at.
  int goal_index() const { return goal_index_; }
  const PlannerStats& stats() const { return stats_; }

 private:
  struct Tree {
    std::vector<JointVector> q;
    std::vector<int> parent;     // -1 for a root
    std::vector<int> root_goal;  // goal tree: which goal each root is
    int nearest(const JointVector& x) const;
    int add(const JointVector& x, int parent_index);
  };
  enum class Extend { kTrapped, kAdvanced, kReached };

  Extend extend(Tree& tree, int from, const JointVector& target, int& added);
  void build_path(int start_node, int goal_node);
  JointVector sample();

  MotionValidator* motions_;
  JointLimits limits_;
  RrtConnectConfig config_;
  Rng rng_;
  Tree start_tree_;
  Tree goal_tree_;
  bool start_is_a_ = true;  // which tree extends this iteration
  PlannerStatus status_ = PlannerStatus::kIdle;
  Path path_;
  int goal_index_ = -1;
  PlannerStats stats_;
  std::uint64_t checks_at_start_ = 0;
  std::uint64_t motions_at_start_ = 0;
};

}  // namespace labmm::planners::motion
