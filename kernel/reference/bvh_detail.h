// Internal to kernel/reference: primitive distance/intersection tests and a box hierarchy
// built with OCCT's BVH (BVH_BoxSet + BVH_LinearBuilder) and traversed by our own const loop.
#pragma once

#include <BVH_BinaryTree.hxx>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <optional>
#include <vector>

namespace hexweb::reference::detail {

struct PointOnTriangle {
  Eigen::Vector3d point;
  Eigen::Vector3d bary;  // weights of a, b, c
  double squaredDistance;
};

// Exact closest point of triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5).
PointOnTriangle closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c);

struct LineTriangleHit {
  double t;              // p + t·d
  Eigen::Vector3d bary;  // weights of a, b, c
};

// Intersection of the line p + t·d (any t) with triangle abc (Moeller-Trumbore).
std::optional<LineTriangleHit> intersectLineTriangle(const Eigen::Vector3d& p,
                                                     const Eigen::Vector3d& d,
                                                     const Eigen::Vector3d& a,
                                                     const Eigen::Vector3d& b,
                                                     const Eigen::Vector3d& c);

// Closest point of segment ab to p; returns the parameter in [0, 1].
double closestOnSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b);

// Squared distance of p to the box [lo, hi].
double squaredDistanceToBox(const Eigen::Vector3d& p, const BVH_Vec3d& lo, const BVH_Vec3d& hi);

// The smallest |t| with p + t·d in the box [lo, hi], +inf if the line misses it.
double lineBoxDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& d, const BVH_Vec3d& lo,
                       const BVH_Vec3d& hi);

// A bounding-volume hierarchy over boxes. OCCT builds it (linear/Morton builder: ~1 ms for
// 10k boxes); queries walk it with a const, allocation-free loop so that any number of threads
// can query one tree (BVH_Traverse keeps its state in the selector and calls virtuals per node).
class BoxTree {
 public:
  // Builds over boxes[i]; afterwards primitive(k) maps a leaf slot to the index i.
  void build(const std::vector<Eigen::AlignedBox3d>& boxes);
  // Same primitives, moved: recomputes the node boxes bottom-up and keeps the hierarchy (queries
  // stay exact, only less tight as the motion grows). boxes[i] as in build().
  void refit(const std::vector<Eigen::AlignedBox3d>& boxes);
  bool empty() const { return tree_.IsNull() || tree_->Length() == 0; }
  int primitive(int slot) const { return order_[slot]; }

  // Best-first search. boxMetric(lo, hi) gives a lower bound of the metric over a box (+inf to
  // skip); leaf(i, best) tests primitive i and returns the updated best value. Boxes whose lower
  // bound is >= best are pruned, so leaf() must lower `best` only with exact metric values.
  template <class BoxMetric, class Leaf>
  void search(BoxMetric&& boxMetric, Leaf&& leaf,
              double best = std::numeric_limits<double>::infinity()) const;

 private:
  opencascade::handle<BVH_Tree<double, 3>> tree_;
  std::vector<int> order_;
};

template <class BoxMetric, class Leaf>
void BoxTree::search(BoxMetric&& boxMetric, Leaf&& leaf, double best) const {
  if (empty()) return;
  struct Entry {
    int node;
    double bound;
  };
  Entry stack[2 * 64];
  int head = 0;
  stack[head++] = Entry{0, boxMetric(tree_->MinPoint(0), tree_->MaxPoint(0))};
  while (head > 0) {
    const Entry e = stack[--head];
    if (!(e.bound < best)) continue;
    const BVH_Vec4i& info = tree_->NodeInfoBuffer()[e.node];
    if (info.x() != 0) {  // leaf
      for (int k = info.y(); k <= info.z(); ++k) best = leaf(order_[k], best);
      continue;
    }
    const int l = info.y(), r = info.z();
    const double bl = boxMetric(tree_->MinPoint(l), tree_->MaxPoint(l));
    const double br = boxMetric(tree_->MinPoint(r), tree_->MaxPoint(r));
    // Push the farther child first so the nearer one is visited next.
    if (bl < br) {
      if (br < best) stack[head++] = Entry{r, br};
      if (bl < best) stack[head++] = Entry{l, bl};
    } else {
      if (bl < best) stack[head++] = Entry{l, bl};
      if (br < best) stack[head++] = Entry{r, br};
    }
  }
}

}  // namespace hexweb::reference::detail
