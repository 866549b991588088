/// @file
/// The derivative of a metric connection's map, for planar chains (D = 3) and
/// spatial trees (D = 6) alike.
///
/// Both maps are P = -M^-1 B with, in the base frame, M the locked metric of
/// all bodies and column k of B the metric C_k of the bodies joint k moves
/// times joint k's unit twist S_k. Turning joint k by dq moves those bodies by
/// exp(S_k dq), so dC/dq_k = -(ad_k^T C + C ad_k) for a set it moves whole,
/// dS_j/dq_k = ad_k S_j for a joint it carries, and with D_k = dM/dq_k:
///   dP_j/dq_k = M^-1 (ad_k^T B_j - D_k P_j)     joint j moved by joint k (j = k too),
///             = -M^-1 D_k (S_j + P_j)           joint j carrying joint k,
///             = -M^-1 D_k P_j                   joint j on another branch.
/// O(n) per k after one sweep, O(n^2) in all: the structure Pinocchio's
/// centroidal derivatives follow, written once for both groups.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace zpm {

/// How joint j stands to joint k in a tree of bodies on a floating base.
enum class JointRelation : unsigned char {
  kMovedBy,   ///< j's body is among those k moves (and j = k)
  kCarries,   ///< k's body is among those j moves
  kApart,     ///< on branches that meet at the base or above both
};

/// The relation of every pair of joints: constant for a robot, n^2 bytes.
class JointRelations {
 public:
  /// moves(k, j): whether turning joint k moves joint j (true for j = k).
  template <class Moves>
  JointRelations(int n_joints, Moves moves) : n_(n_joints), relations_(static_cast<std::size_t>(n_joints) * n_joints) {
    for (int k = 0; k < n_; ++k)
      for (int j = 0; j < n_; ++j)
        relations_[index(j, k)] = moves(k, j)   ? JointRelation::kMovedBy
                                  : moves(j, k) ? JointRelation::kCarries
                                                : JointRelation::kApart;
  }
  int n_joints() const { return n_; }
  JointRelation operator()(int j, int k) const { return relations_[index(j, k)]; }

 private:
  std::size_t index(int j, int k) const { return static_cast<std::size_t>(k) * n_ + j; }
  int n_;
  std::vector<JointRelation> relations_;
};

/// ad_xi, the matrix of the Lie bracket with xi: [[0, -w, v_y], [w, 0, -v_x],
/// [0, 0, 0]] on se(2), [[skew(w), skew(v)], [0, skew(w)]] on se(3).
template <int D>
Eigen::Matrix<double, D, D> bracket_matrix(const Eigen::Matrix<double, D, 1>& xi);

/// What the sweep that built P leaves for its derivative: M^-1, and per joint
/// k the moved metric C_k, the twist S_k and B_k = C_k S_k, all in the base
/// frame. Sized once for n joints.
template <int D>
struct MetricSweep {
  using Square = Eigen::Matrix<double, D, D>;
  using Vector = Eigen::Matrix<double, D, 1>;
  explicit MetricSweep(int n_joints)
      : moved(static_cast<std::size_t>(n_joints)), twists(D, n_joints), coupling(D, n_joints),
        carried(D, n_joints), change(D, n_joints) {}
  Square locked_inverse;
  std::vector<Square> moved;
  Eigen::Matrix<double, D, Eigen::Dynamic> twists, coupling;
  Eigen::Matrix<double, D, Eigen::Dynamic> carried, change;  ///< scratch of metric_map_derivative
};

/// dP/dq_k for every k from a filled sweep and P: block k (columns k n .. k n
/// + n - 1) of derivative (D x n^2) is dP/dq_k.
template <int D>
void metric_map_derivative(MetricSweep<D>& sweep, const JointRelations& relations,
                           const Eigen::Ref<const Eigen::Matrix<double, D, Eigen::Dynamic>>& p,
                           Eigen::Ref<Eigen::Matrix<double, D, Eigen::Dynamic>> derivative);

}  // namespace zpm
