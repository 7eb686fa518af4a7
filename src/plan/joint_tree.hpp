#pragma once
// Internal to the plan module: a tree of joint configurations for RRT-Connect, stored flat (node
// after node, n joints each) so that the nearest-neighbour scan runs over one contiguous array.
#include <vector>

#include <Eigen/Core>

#include "sphereguard/plan/motion_plan.hpp"

namespace sphereguard::plan_detail {

/// Configurations (rad), each with its parent and the edge parent -> node: probed when added,
/// certified (with its certificate) once it lies on a candidate path. Nodes cut off by a failed
/// edge stay in the arrays but are dead: never nearest, never a parent again.
class JointTree {
 public:
  explicit JointTree(int dof, int capacity = 512) : dof_(dof) {
    q_.reserve(static_cast<std::size_t>(capacity * dof));
    parent_.reserve(static_cast<std::size_t>(capacity));
    edge_.reserve(static_cast<std::size_t>(capacity));
    certified_.reserve(static_cast<std::size_t>(capacity));
    alive_.reserve(static_cast<std::size_t>(capacity));
  }

  /// Removes every node; the arrays keep their capacity.
  void clear() {
    q_.clear();
    parent_.clear();
    edge_.clear();
    certified_.clear();
    alive_.clear();
  }

  int size() const { return static_cast<int>(parent_.size()); }
  int last() const { return size() - 1; }
  int parent(int i) const { return parent_[at(i)]; }
  /// Whether parent(i) -> i is certified, and its certificate when it is.
  bool certified(int i) const { return certified_[at(i)] != 0; }
  const PlannedSegment& edge(int i) const { return edge_[at(i)]; }

  /// Appends q under `parent` (-1 for the root) with a not yet certified edge.
  void add(const Eigen::VectorXd& q, int parent) {
    q_.insert(q_.end(), q.data(), q.data() + dof_);
    parent_.push_back(parent);
    edge_.push_back({});
    certified_.push_back(parent < 0);  // the root has no edge to certify
    alive_.push_back(1);
  }

  /// Records the certificate of parent(i) -> i.
  void set_certified(int i, const PlannedSegment& edge) {
    edge_[at(i)] = edge;
    certified_[at(i)] = 1;
  }

  /// Kills node i and every node below it (children come after their parents).
  void cut(int i) {
    alive_[at(i)] = 0;
    for (int k = i + 1; k < size(); ++k) {
      if (!alive_[at(parent(k))]) alive_[at(k)] = 0;
    }
  }

  /// Copies node i into q (no allocation when q already has dof entries).
  void load(int i, Eigen::VectorXd& q) const {
    q = Eigen::Map<const Eigen::VectorXd>(q_.data() + at(i) * static_cast<std::size_t>(dof_), dof_);
  }

  /// The live node nearest to q in Euclidean joint distance (the first of equals; the root is
  /// never cut): a linear scan.
  int nearest(const Eigen::VectorXd& q) const {
    int best = 0;
    double best_d2 = -1.0;
    const double* node = q_.data();
    for (int i = 0; i < size(); ++i, node += dof_) {
      if (!alive_[at(i)]) continue;
      double d2 = 0.0;
      for (int j = 0; j < dof_; ++j) {
        const double d = node[j] - q[j];
        d2 += d * d;
      }
      if (best_d2 < 0.0 || d2 < best_d2) {
        best_d2 = d2;
        best = i;
      }
    }
    return best;
  }

 private:
  static std::size_t at(int i) { return static_cast<std::size_t>(i); }

  int dof_;
  std::vector<double> q_;
  std::vector<int> parent_;
  std::vector<PlannedSegment> edge_;
  std::vector<char> certified_;
  std::vector<char> alive_;
};

}  // namespace sphereguard::plan_detail
