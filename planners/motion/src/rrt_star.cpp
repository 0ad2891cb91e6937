#include "labmm/planners/motion/rrt_star.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace labmm::planners::motion {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

void RrtStar::Tree::clear(std::size_t capacity) {
  for (auto* v : {&parent, &first_child, &next_sibling, &root_goal}) {
    v->clear();
    v->reserve(capacity);
  }
  q.clear();
  q.reserve(capacity);
  cost.clear();
  cost.reserve(capacity);
}

int RrtStar::Tree::add(const JointVector& x, int parent_index, double edge_cost, int goal) {
  const int id = static_cast<int>(q.size());
  q.push_back(x);
  parent.push_back(parent_index);
  cost.push_back(parent_index < 0 ? 0.0 : cost[static_cast<std::size_t>(parent_index)] + edge_cost);
  first_child.push_back(-1);
  next_sibling.push_back(-1);
  root_goal.push_back(parent_index < 0 ? goal : root_goal[static_cast<std::size_t>(parent_index)]);
  if (parent_index >= 0) {
    next_sibling[static_cast<std::size_t>(id)] =
        first_child[static_cast<std::size_t>(parent_index)];
    first_child[static_cast<std::size_t>(parent_index)] = id;
  }
  return id;
}

void RrtStar::Tree::reparent(int node, int new_parent, double edge_cost, std::vector<int>& stack) {
  const auto n = static_cast<std::size_t>(node);
  const int old = parent[n];
  // Unlink from the old parent's child list.
  int* link = &first_child[static_cast<std::size_t>(old)];
  while (*link != node) {
    link = &next_sibling[static_cast<std::size_t>(*link)];
  }
  *link = next_sibling[n];
  parent[n] = new_parent;
  next_sibling[n] = first_child[static_cast<std::size_t>(new_parent)];
  first_child[static_cast<std::size_t>(new_parent)] = node;
  cost[n] = cost[static_cast<std::size_t>(new_parent)] + edge_cost;
  // The subtree's costs all drop by the same amount.
  stack.clear();
  for (int c = first_child[n]; c >= 0; c = next_sibling[static_cast<std::size_t>(c)]) {
    stack.push_back(c);
  }
  while (!stack.empty()) {
    const int c = stack.back();
    stack.pop_back();
    const auto cs = static_cast<std::size_t>(c);
    const auto p = static_cast<std::size_t>(parent[cs]);
    cost[cs] = cost[p] + (q[cs] - q[p]).norm();
    root_goal[cs] = root_goal[p];
    for (int g = first_child[cs]; g >= 0; g = next_sibling[static_cast<std::size_t>(g)]) {
      stack.push_back(g);
    }
  }
}

int RrtStar::Tree::nearest(const JointVector& x) const {
  int best = -1;
  double best_d = kInf;
  for (int i = 0; i < static_cast<int>(q.size()); ++i) {
    const double d = (q[static_cast<std::size_t>(i)] - x).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

RrtStar::RrtStar(MotionValidator& motions, const JointLimits& limits, RrtStarConfig config)
    : motions_(&motions), limits_(limits), config_(config) {}

void RrtStar::k_nearest(const Tree& tree, const JointVector& x, int k) {
  // The k nearest by insertion into a sorted fixed-capacity list.
  near_.clear();
  near_d2_.clear();
  for (int i = 0; i < static_cast<int>(tree.q.size()); ++i) {
    const double d = (tree.q[static_cast<std::size_t>(i)] - x).squaredNorm();
    if (static_cast<int>(near_.size()) == k && d >= near_d2_.back()) {
      continue;
    }
    if (static_cast<int>(near_.size()) < k) {
      near_.push_back(i);
      near_d2_.push_back(d);
    } else {
      near_.back() = i;
      near_d2_.back() = d;
    }
    for (std::size_t j = near_.size() - 1; j > 0 && near_d2_[j] < near_d2_[j - 1]; --j) {
      std::swap(near_d2_[j], near_d2_[j - 1]);
      std::swap(near_[j], near_[j - 1]);
    }
  }
}

int RrtStar::insert(Tree& tree, const JointVector& q, int from) {
  const double n = static_cast<double>(tree.q.size() + 1);
  // k_RRT = e (1 + 1/d) log n, the bound of Karaman & Frazzoli for k-nearest RRT*.
  const int k =
      std::min(config_.max_neighbours,
               static_cast<int>(std::ceil(2.718281828 * (1.0 + 1.0 / 6.0) * std::log(n))));
  k_nearest(tree, q, std::max(k, 1));
  // Choose the parent: candidates by the cost through them, the first collision-free one wins.
  order_.resize(near_.size());
  std::iota(order_.begin(), order_.end(), 0);
  auto through = [&](int idx) {
    const int node = near_[static_cast<std::size_t>(idx)];
    return tree.cost[static_cast<std::size_t>(node)] +
           std::sqrt(near_d2_[static_cast<std::size_t>(idx)]);
  };
  std::sort(order_.begin(), order_.end(), [&](int a, int b) { return through(a) < through(b); });
  int parent = from;
  double parent_cost = tree.cost[static_cast<std::size_t>(from)] +
                       (q - tree.q[static_cast<std::size_t>(from)]).norm();
  for (int idx : order_) {
    const int cand = near_[static_cast<std::size_t>(idx)];
    if (through(idx) >= parent_cost) {
      break;
    }
    if (cand == from || motions_->check_motion(tree.q[static_cast<std::size_t>(cand)], q)) {
      parent = cand;
      parent_cost = through(idx);
      break;
    }
  }
  const int id = tree.add(q, parent, (q - tree.q[static_cast<std::size_t>(parent)]).norm(), -1);
  // Rewire: neighbours that get cheaper through the new node.
  for (std::size_t i = 0; i < near_.size(); ++i) {
    const int x = near_[i];
    if (x == parent) {
      continue;
    }
    const double d = std::sqrt(near_d2_[i]);
    if (tree.cost[static_cast<std::size_t>(id)] + d + 1e-12 <
            tree.cost[static_cast<std::size_t>(x)] &&
        motions_->check_motion(q, tree.q[static_cast<std::size_t>(x)])) {
      tree.reparent(x, id, d, stack_);
    }
  }
  return id;
}

JointVector RrtStar::sample() {
  JointVector q;
  if (config_.informed && best_connection_ >= 0) {
    const JointVector& goal = goals_[static_cast<std::size_t>(goal_index_)];
    const double c_min = (goal - start_q_).norm();
    const double c = best_cost_;
    if (c > c_min + 1e-9) {
      // Uniform in the prolate hyperspheroid with foci start and goal: a unit-ball sample,
      // scaled, then turned so its first axis lies along start -> goal (a Householder
      // reflection is orthogonal, enough for a symmetric ball).
      const JointVector e = (goal - start_q_) / c_min;
      JointVector v = -e;
      v[0] += 1.0;
      const double vv = v.squaredNorm();
      for (int attempt = 0; attempt < 16; ++attempt) {
        JointVector x;
        for (int i = 0; i < 6; ++i) {
          x[i] = rng_.normal();
        }
        x *= std::pow(rng_.uniform01(), 1.0 / 6.0) / x.norm();
        x[0] *= 0.5 * c;
        x.tail<5>() *= 0.5 * std::sqrt(c * c - c_min * c_min);
        if (vv > 1e-18) {
          x -= v * (2.0 * v.dot(x) / vv);
        }
        q = 0.5 * (start_q_ + goal) + x;
        if (limits_.contains(q)) {
          return q;
        }
      }
    }
  }
  for (int i = 0; i < q.size(); ++i) {
    q[i] = rng_.uniform(limits_.lower[i], limits_.upper[i]);
  }
  return q;
}

PlannerStatus RrtStar::start(const PlanRequest& request, std::uint64_t seed) {
  rng_.reseed(seed);
  stats_ = {};
  path_.clear();
  goal_index_ = -1;
  best_cost_ = kInf;
  best_connection_ = -1;
  first_solution_iteration_ = -1;
  active_ = 0;
  checks_at_start_ = motions_->state_checks();
  motions_at_start_ = motions_->motion_checks();
  trees_[0].clear(config_.max_nodes);
  trees_[1].clear(config_.max_nodes);
  connections_.clear();
  connections_.reserve(4096);
  near_.reserve(static_cast<std::size_t>(config_.max_neighbours));
  near_d2_.reserve(static_cast<std::size_t>(config_.max_neighbours));
  order_.reserve(static_cast<std::size_t>(config_.max_neighbours));
  stack_.reserve(config_.max_nodes);
  goals_ = request.goals;
  start_q_ = request.start;
  if (!limits_.contains(request.start) || !motions_->check_state(request.start)) {
    return status_ = PlannerStatus::kStartInvalid;
  }
  trees_[0].add(request.start, -1, 0.0, -1);
  std::vector<int> order(request.goals.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return (request.goals[static_cast<std::size_t>(a)] - request.start).squaredNorm() <
           (request.goals[static_cast<std::size_t>(b)] - request.start).squaredNorm();
  });
  for (int g : order) {
    const JointVector& q = request.goals[static_cast<std::size_t>(g)];
    if (limits_.contains(q) && motions_->check_state(q)) {
      trees_[1].add(q, -1, 0.0, g);
    }
  }
  if (trees_[1].q.empty()) {
    return status_ = PlannerStatus::kGoalInvalid;
  }
  const int attempts =
      std::min<int>(config_.direct_goal_attempts, static_cast<int>(trees_[1].q.size()));
  for (int r = 0; r < attempts; ++r) {
    // Goals are sorted by distance: the first straight motion that is free is optimal.
    if (motions_->check_motion(request.start, trees_[1].q[static_cast<std::size_t>(r)])) {
      path_ = {request.start, trees_[1].q[static_cast<std::size_t>(r)]};
      goal_index_ = trees_[1].root_goal[static_cast<std::size_t>(r)];
      best_cost_ = path_length(path_);
      first_solution_iteration_ = 0;
      return status_ = PlannerStatus::kSolved;
    }
  }
  return status_ = PlannerStatus::kRunning;
}

void RrtStar::update_best() {
  // Rewiring lowers costs anywhere in the trees, so every connection is re-evaluated.
  for (int i = 0; i < static_cast<int>(connections_.size()); ++i) {
    const Connection& c = connections_[static_cast<std::size_t>(i)];
    const double cost = trees_[0].cost[static_cast<std::size_t>(c.start_node)] +
                        trees_[1].cost[static_cast<std::size_t>(c.goal_node)];
    if (cost < best_cost_ - 1e-12 || best_connection_ < 0) {
      best_cost_ = cost;
      best_connection_ = i;
      goal_index_ = trees_[1].root_goal[static_cast<std::size_t>(c.goal_node)];
    }
  }
}

PlannerStatus RrtStar::step(std::uint64_t iterations) {
  if (status_ != PlannerStatus::kRunning) {
    return status_;
  }
  for (std::uint64_t k = 0; k < iterations; ++k) {
    if (stats_.expansions >= config_.max_iterations) {
      break;
    }
    ++stats_.expansions;
    Tree& a = trees_[active_];
    Tree& b = trees_[1 - active_];
    if (a.q.size() >= config_.max_nodes || b.q.size() >= config_.max_nodes) {
      stats_.expansions = config_.max_iterations;
      break;
    }
    const JointVector target = sample();
    const int from = a.nearest(target);
    const JointVector d = target - a.q[static_cast<std::size_t>(from)];
    const double dist = d.norm();
    const JointVector q_new =
        dist <= config_.step_rad
            ? target
            : JointVector(a.q[static_cast<std::size_t>(from)] + d * (config_.step_rad / dist));
    if (motions_->check_motion(a.q[static_cast<std::size_t>(from)], q_new)) {
      const int a_new = insert(a, q_new, from);
      // Greedy connection of the other tree to the new node, every step an RRT* insertion.
      const JointVector goal_q = a.q[static_cast<std::size_t>(a_new)];
      int b_from = b.nearest(goal_q);
      while (b.q.size() < config_.max_nodes) {
        const JointVector db = goal_q - b.q[static_cast<std::size_t>(b_from)];
        const double lb = db.norm();
        const bool reaches = lb <= config_.step_rad;
        const JointVector q_b =
            reaches
                ? goal_q
                : JointVector(b.q[static_cast<std::size_t>(b_from)] + db * (config_.step_rad / lb));
        if (!motions_->check_motion(b.q[static_cast<std::size_t>(b_from)], q_b)) {
          break;
        }
        b_from = insert(b, q_b, b_from);
        if (reaches) {
          const bool a_is_start = active_ == 0;
          connections_.push_back({a_is_start ? a_new : b_from, a_is_start ? b_from : a_new});
          if (first_solution_iteration_ < 0) {
            first_solution_iteration_ = static_cast<std::int64_t>(stats_.expansions);
          }
          break;
        }
      }
    }
    if (!connections_.empty()) {
      update_best();
    }
    active_ = 1 - active_;
  }
  stats_.nodes = trees_[0].q.size() + trees_[1].q.size();
  stats_.state_checks = motions_->state_checks() - checks_at_start_;
  stats_.motion_checks = motions_->motion_checks() - motions_at_start_;
  if (stats_.expansions >= config_.max_iterations) {
    if (best_connection_ < 0) {
      return status_ = PlannerStatus::kBudgetExhausted;
    }
    const Connection& c = connections_[static_cast<std::size_t>(best_connection_)];
    path_.clear();
    for (int i = c.start_node; i >= 0; i = trees_[0].parent[static_cast<std::size_t>(i)]) {
      path_.push_back(trees_[0].q[static_cast<std::size_t>(i)]);
    }
    std::reverse(path_.begin(), path_.end());
    for (int i = trees_[1].parent[static_cast<std::size_t>(c.goal_node)]; i >= 0;
         i = trees_[1].parent[static_cast<std::size_t>(i)]) {
      path_.push_back(trees_[1].q[static_cast<std::size_t>(i)]);
    }
    return status_ = PlannerStatus::kSolved;
  }
  return status_;
}

PlannerStatus RrtStar::finish() {
  while (status_ == PlannerStatus::kRunning) {
    step(256);
  }
  return status_;
}

}  // namespace labmm::planners::motion
