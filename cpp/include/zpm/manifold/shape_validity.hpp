/// @file
/// What planning needs to know of a scene: whether a shape (joint
/// configuration) is valid and whether the straight joint motion between two
/// is valid throughout, with the base held static at its pose (the paper's
/// definition of a collision-free path). The planar CollisionWorld implements
/// it, as does JointLimits below; the OMPL space (ompl_space.hpp) and
/// plan_once see nothing else.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "zpm/math/types.hpp"

namespace zpm {

class ShapeValidity {
 public:
  /// Per-query scratch; one per thread, from the same object's make_scratch().
  class Scratch {
   public:
    virtual ~Scratch() = default;
  };

  virtual ~ShapeValidity() = default;

  virtual int n_joints() const = 0;
  /// n_joints x 2 rows (lower, upper).
  virtual const RowMatrix& joint_limits() const = 0;
  virtual std::unique_ptr<Scratch> make_scratch() const = 0;

  /// Each throws std::invalid_argument naming theta (a or b) unless it is a
  /// finite vector of n_joints values.
  virtual bool is_valid(const Eigen::Ref<const Eigen::VectorXd>& theta, Scratch& query) const = 0;
  /// A distance to the nearest invalid shape's boundary, in the scene's own
  /// measure (zero or negative inside), +inf with nothing to measure against.
  virtual double clearance(const Eigen::Ref<const Eigen::VectorXd>& theta, Scratch& query) const = 0;
  /// Whether the valid shapes form a convex set, so that no straight motion between two valid shapes collides;
  /// a scene of obstacles or self-collision answers false, whatever its layout.
  virtual bool is_convex() const = 0;
  /// Valid throughout, not only at samples; last_valid, if given, receives the
  /// fraction of the motion certified from a when it is not.
  virtual bool is_motion_valid(const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b,
                               Scratch& query, double* last_valid = nullptr) const = 0;
};

/// Certifies the motion a -> b (the part [from, to] of a longer one) by
/// bisection: certify(a, b) returns 1 (certified valid), 0 (contact) or -1
/// (undecided: split in halves), at most depth_left levels deep and budget
/// calls in all. last_valid, if given, receives the end of the part certified
/// from the start.
template <class Certify>
bool certify_by_bisection(Certify& certify, const Eigen::VectorXd& a, const Eigen::VectorXd& b, int depth_left,
                          int& budget, double from, double to, double* last_valid) {
  if (budget-- <= 0) return false;
  const int verdict = certify(a, b);
  if (verdict == 1) {
    if (last_valid) *last_valid = to;
    return true;
  }
  if (verdict == 0 || depth_left == 0) return false;
  const Eigen::VectorXd mid = 0.5 * (a + b);
  const double middle = 0.5 * (from + to);
  return certify_by_bisection(certify, a, mid, depth_left - 1, budget, from, middle, last_valid) &&
         certify_by_bisection(certify, mid, b, depth_left - 1, budget, middle, to, last_valid);
}

/// Calls of certify one motion check may make: a motion that grazes a
/// contact along its length splits into ever more parts (a planar emplacement
/// step once took 18 ms, past the planner's time limit); beyond this many it
/// counts as contact, like one still undecided at the deepest level.
inline constexpr int kMaxCertifications = 256;

/// The body of a collision world's is_motion_valid: both ends valid (the
/// joint box is convex, so its limits hold throughout), then certify_by_bisection.
template <class Certify>
bool certify_motion(const ShapeValidity& world, const Eigen::Ref<const Eigen::VectorXd>& a,
                    const Eigen::Ref<const Eigen::VectorXd>& b, ShapeValidity::Scratch& query, Certify certify,
                    int max_depth, double* last_valid) {
  if (last_valid) *last_valid = 0.0;
  if (!world.is_valid(a, query) || !world.is_valid(b, query)) return false;
  int budget = kMaxCertifications;
  return certify_by_bisection(certify, a, b, max_depth, budget, 0.0, 1.0, last_valid);
}

/// A scene of joint limits alone (free space, no self-collision): for robots
/// whose geometry is not modelled. The joint box is convex, so a straight
/// motion is valid iff both ends are; clearance is the least distance (rad)
/// to a limit.
class JointLimits final : public ShapeValidity {
 public:
  /// limits: n x 2 rows (lower, upper), lower <= upper, finite.
  explicit JointLimits(const Eigen::Ref<const RowMatrix>& limits);

  int n_joints() const override { return static_cast<int>(limits_.rows()); }
  const RowMatrix& joint_limits() const override { return limits_; }
  std::unique_ptr<Scratch> make_scratch() const override { return std::make_unique<Scratch>(); }
  bool is_valid(const Eigen::Ref<const Eigen::VectorXd>& theta, Scratch& query) const override;
  double clearance(const Eigen::Ref<const Eigen::VectorXd>& theta, Scratch& query) const override;
  bool is_convex() const override { return true; }
  bool is_motion_valid(const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b,
                       Scratch& query, double* last_valid = nullptr) const override;

 private:
  RowMatrix limits_;
};

/// A MotionCheck against world with a scratch of its own (one thread at a
/// time), or one that allows every motion when world is null.
MotionCheck motion_check(const ShapeValidity* world);

}  // namespace zpm
