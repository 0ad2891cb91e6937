#include "labmm/planners/motion/rrt_connect.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

namespace labmm::planners::motion {

int RrtConnect::Tree::nearest(const JointVector& x) const {
  // A linear scan over contiguous states: the trees stay in the hundreds of nodes, where this
  // beats any index and allocates nothing.
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < static_cast<int>(q.size()); ++i) {
    const double d = (q[static_cast<std::size_t>(i)] - x).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

int RrtConnect::Tree::add(const JointVector& x, int parent_index) {
  q.push_back(x);
  parent.push_back(parent_index);
  return static_cast<int>(q.size()) - 1;
}

RrtConnect::RrtConnect(MotionValidator& motions, const JointLimits& limits, RrtConnectConfig config)
    : motions_(&motions), limits_(limits), config_(config) {}

JointVector RrtConnect::sample() {
  JointVector q;
  for (int i = 0; i < q.size(); ++i) {
    q[i] = rng_.uniform(limits_.lower[i], limits_.upper[i]);
  }
  return q;
}

PlannerStatus RrtConnect::start(const PlanRequest& request, std::uint64_t seed) {
  rng_.reseed(seed);
  stats_ = {};
  path_.clear();
  goal_index_ = -1;
  start_is_a_ = true;
  checks_at_start_ = motions_->state_checks();
  motions_at_start_ = motions_->motion_checks();
  for (Tree* t : {&start_tree_, &goal_tree_}) {
    t->q.clear();
    t->parent.clear();
    t->root_goal.clear();
    t->q.reserve(config_.max_nodes);
    t->parent.reserve(config_.max_nodes);
  }
  path_.reserve(256);

  if (!limits_.contains(request.start) || !motions_->check_state(request.start)) {
    return status_ = PlannerStatus::kStartInvalid;
  }
  start_tree_.add(request.start, -1);
  // Goals: valid ones become roots of the goal tree, nearest to the start first.
  std::vector<int> order(request.goals.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return (request.goals[static_cast<std::size_t>(a)] - request.start).squaredNorm() <
           (request.goals[static_cast<std::size_t>(b)] - request.start).squaredNorm();
  });
  for (int g : order) {
    const JointVector& q = request.goals[static_cast<std::size_t>(g)];
    if (limits_.contains(q) && motions_->check_state(q)) {
      goal_tree_.add(q, -1);
      goal_tree_.root_goal.push_back(g);
    }
  }
  if (goal_tree_.q.empty()) {
    return status_ = PlannerStatus::kGoalInvalid;
  }
  const int attempts =
      std::min<int>(config_.direct_goal_attempts, static_cast<int>(goal_tree_.q.size()));
  for (int r = 0; r < attempts; ++r) {
    if (motions_->check_motion(request.start, goal_tree_.q[static_cast<std::size_t>(r)])) {
      build_path(0, r);
      return status_ = PlannerStatus::kSolved;
    }
  }
  return status_ = PlannerStatus::kRunning;
}

RrtConnect::Extend RrtConnect::extend(Tree& tree, int from, const JointVector& target, int& added) {
  const JointVector& q_from = tree.q[static_cast<std::size_t>(from)];
  const JointVector d = target - q_from;
  const double dist = d.norm();
  const bool reaches = dist <= config_.step_rad;
  const JointVector q_new = reaches ? target : JointVector(q_from + d * (config_.step_rad / dist));
  if (tree.q.size() >= config_.max_nodes || !motions_->check_motion(q_from, q_new)) {
    return Extend::kTrapped;
  }
  added = tree.add(q_new, from);
  return reaches ? Extend::kReached : Extend::kAdvanced;
}

PlannerStatus RrtConnect::step(std::uint64_t expansions) {
  if (status_ != PlannerStatus::kRunning) {
    return status_;
  }
  for (std::uint64_t k = 0; k < expansions; ++k) {
    if (stats_.expansions >= config_.max_expansions) {
      status_ = PlannerStatus::kBudgetExhausted;
      break;
    }
    ++stats_.expansions;
    Tree& a = start_is_a_ ? start_tree_ : goal_tree_;
    Tree& b = start_is_a_ ? goal_tree_ : start_tree_;
    const JointVector target = sample();
    int a_new = -1;
    if (extend(a, a.nearest(target), target, a_new) != Extend::kTrapped) {
      // Connect: walk b towards the new state from its nearest node, re-using each added node
      // (it is the nearest to the target along the ray) instead of searching again.
      const JointVector& goal_q = a.q[static_cast<std::size_t>(a_new)];
      int from = b.nearest(goal_q);
      Extend e = Extend::kAdvanced;
      int b_new = from;
      while (e == Extend::kAdvanced) {
        e = extend(b, from, goal_q, b_new);
        from = b_new;
      }
      if (e == Extend::kReached) {
        if (start_is_a_) {
          build_path(a_new, b_new);
        } else {
          build_path(b_new, a_new);
        }
        status_ = PlannerStatus::kSolved;
        break;
      }
    }
    start_is_a_ = !start_is_a_;
  }
  stats_.nodes = start_tree_.q.size() + goal_tree_.q.size();
  stats_.state_checks = motions_->state_checks() - checks_at_start_;
  stats_.motion_checks = motions_->motion_checks() - motions_at_start_;
  return status_;
}

void RrtConnect::build_path(int start_node, int goal_node) {
  path_.clear();
  for (int i = start_node; i >= 0; i = start_tree_.parent[static_cast<std::size_t>(i)]) {
    path_.push_back(start_tree_.q[static_cast<std::size_t>(i)]);
  }
  std::reverse(path_.begin(), path_.end());
  int root = goal_node;
  // The goal-tree node equal to the start tree's last state is skipped (same state twice).
  int i = goal_node;
  if (!path_.empty() && (goal_tree_.q[static_cast<std::size_t>(i)] - path_.back()).norm() == 0.0) {
    root = i;
    i = goal_tree_.parent[static_cast<std::size_t>(i)];
  }
  for (; i >= 0; i = goal_tree_.parent[static_cast<std::size_t>(i)]) {
    path_.push_back(goal_tree_.q[static_cast<std::size_t>(i)]);
    root = i;
  }
  goal_index_ = goal_tree_.root_goal[static_cast<std::size_t>(root)];
  stats_.nodes = start_tree_.q.size() + goal_tree_.q.size();
  stats_.state_checks = motions_->state_checks() - checks_at_start_;
  stats_.motion_checks = motions_->motion_checks() - motions_at_start_;
}

}  // namespace labmm::planners::motion
