#pragma once
// Asymptotically optimal planning with an iteration budget: bidirectional RRT* (two trees,
// each insertion choosing the cheapest collision-free parent among the k nearest and rewiring
// them, k = k_rrt·log n as in Karaman & Frazzoli), with RRT-Connect's greedy connection between
// the trees so that a first solution comes about as fast as RRT-Connect's, and informed
// sampling (Gammell et al.) inside the ellipsoid of the best cost once one exists.
//
// Bounded slices as RrtConnect: start(), then step(n) runs at most n iterations; the status
// stays kRunning until the budget is spent, then kSolved (the best path) or kBudgetExhausted.
#include <cstdint>
#include <vector>

#include "labmm/planners/motion/motion_validator.hpp"
#include "labmm/planners/motion/planner_types.hpp"
#include "labmm/planners/motion/rng.hpp"

namespace labmm::planners::motion {

struct RrtStarConfig {
  double step_rad = 1.0;
  std::uint64_t max_iterations = 4000;  // the budget (about 0.2 s median in the lab scene)
  std::uint64_t max_nodes = 30000;      // per tree
  int direct_goal_attempts = 4;
  bool informed = true;
  int max_neighbours = 48;
};

class RrtStar {
 public:
  RrtStar(MotionValidator& motions, const JointLimits& limits, RrtStarConfig config = {});

  PlannerStatus start(const PlanRequest& request, std::uint64_t seed);
  PlannerStatus step(std::uint64_t iterations);
  // Runs to the end of the budget.
  PlannerStatus finish();
  PlannerStatus status() const { return status_; }

  const Path& path() const { return path_; }
  int goal_index() const { return goal_index_; }
  // Cost of the best solution so far (rad), +inf when none.
  double best_cost() const { return best_cost_; }
  // Iteration at which the first solution appeared (0: the straight motion), -1 if none.
  std::int64_t first_solution_iteration() const { return first_solution_iteration_; }
  const PlannerStats& stats() const { return stats_; }

 private:
  struct Tree {
    std::vector<JointVector> q;
    std::vector<int> parent;
    std::vector<double> cost;
    std::vector<int> first_child;
    std::vector<int> next_sibling;
    std::vector<int> root_goal;  // per node: the goal its root is (goal tree)
    void clear(std::size_t capacity);
    int add(const JointVector& x, int parent_index, double edge_cost, int goal);
    void reparent(int node, int new_parent, double edge_cost, std::vector<int>& stack);
    int nearest(const JointVector& x) const;
  };
  struct Connection {
    int start_node;
    int goal_node;
  };

  // RRT* insertion of q (already known valid as a state) with a known-valid edge from `from`.
  int insert(Tree& tree, const JointVector& q, int from);
  void k_nearest(const Tree& tree, const JointVector& q, int k);
  JointVector sample();
  void update_best();

  MotionValidator* motions_;
  JointLimits limits_;
  RrtStarConfig config_;
  Rng rng_;
  Tree trees_[2];  // 0: start tree, 1: goal tree
  int active_ = 0;
  std::vector<Connection> connections_;
  std::vector<int> near_;
  std::vector<double> near_d2_;
  std::vector<int> order_;
  std::vector<int> stack_;
  std::vector<JointVector> goals_;
  JointVector start_q_ = JointVector::Zero();
  PlannerStatus status_ = PlannerStatus::kIdle;
  Path path_;
  int goal_index_ = -1;
  double best_cost_ = 0.0;
  int best_connection_ = -1;
  std::int64_t first_solution_iteration_ = -1;
  PlannerStats stats_;
  std::uint64_t checks_at_start_ = 0;
  std::uint64_t motions_at_start_ = 0;
};

}  // namespace labmm::planners::motion
