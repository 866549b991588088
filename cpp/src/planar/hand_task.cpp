#include "zpm/planar/hand_task.hpp"

#include <cmath>
#include <stdexcept>

#include "zpm/math/checks.hpp"

namespace zpm {

namespace {

std::vector<TaskRows> hand_rows(const std::vector<HandTarget>& targets) {
  std::vector<TaskRows> rows;
  int next = 0;
  for (const HandTarget& target : targets) {
    rows.push_back({next, 2, target.tolerance});
    next += 2;
    if (target.angle) rows.push_back({next++, 1, target.angle_tolerance});
  }
  return rows;
}

struct HandScratch final : TaskMap::Scratch {
  explicit HandScratch(const Chain& chain) : state(chain), hands(4, chain.n_joints()) {}
  ChainData state;
  Eigen::Matrix<double, 4, Eigen::Dynamic> hands;
};

// The angle a - b wrapped into (-pi, pi].
double angle_difference(double a, double b) { return std::remainder(a - b, 2.0 * M_PI); }

}  // namespace

HandTask::HandTask(const Chain& chain, const Pose2& base_pose, std::vector<HandTarget> targets)
    : TaskMap(chain.n_joints(), hand_rows(targets)), chain_(chain), base_pose_(base_pose), targets_(std::move(targets)) {
  require_pose("base_pose", base_pose_);
  for (const HandTarget& target : targets_) {
    if (target.hand != 0 && target.hand != 1) throw std::invalid_argument("hand must be 0 (left) or 1 (right)");
    if (!target.position.allFinite() || (target.angle && !std::isfinite(*target.angle)))
      throw std::invalid_argument("a hand target must be finite");
  }
}

std::unique_ptr<TaskMap::Scratch> HandTask::make_scratch() const { return std::make_unique<HandScratch>(chain_); }

void HandTask::evaluate(const Eigen::Ref<const Eigen::VectorXd>& q, Scratch& scratch,
                        Eigen::Ref<Eigen::VectorXd> residual, Eigen::Ref<Eigen::MatrixXd> jacobian) const {
  require_size("q", q.size(), n_joints());
  auto& work = static_cast<HandScratch&>(scratch);
  forward_kinematics(chain_, q, work.state);
  const Eigen::Matrix2d hands = hand_positions(chain_, work.state);
  hand_jacobian(chain_, work.state, work.hands);
  const double c = std::cos(base_pose_.z()), s = std::sin(base_pose_.z());
  const Eigen::Matrix2d turn = (Eigen::Matrix2d() << c, -s, s, c).finished();
  int row = 0;
  for (const HandTarget& target : targets_) {
    residual.segment<2>(row) = target.position - (base_pose_.head<2>() + turn * hands.col(target.hand));
    jacobian.middleRows<2>(row) = turn * work.hands.middleRows<2>(2 * target.hand);
    row += 2;
    if (!target.angle) continue;
    // The hand's link turns with every joint between it and the base, by the joint's sign.
    const int link = target.hand == 0 ? 0 : chain_.n_links - 1;
    residual(row) = angle_difference(*target.angle, base_pose_.z() + work.state.link_poses(2, link));
    for (int j = 0; j < chain_.n_joints(); ++j)
      jacobian(row, j) = chain_.moves_with(j, link) ? chain_.joint_sign(j) : 0.0;
    ++row;
  }
}

}  // namespace zpm
