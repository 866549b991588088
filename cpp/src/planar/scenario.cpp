#include "zpm/planar/scenario.hpp"

#include "zpm/math/checks.hpp"
#include "zpm/planar/collision_world.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace zpm {

RowMatrix u_shapes(const Chain& chain) {
  const int b = chain.base_link, n = chain.n_joints();
  RowMatrix shapes = RowMatrix::Zero(static_cast<Eigen::Index>(b) * (n - b), n);
  Eigen::Index row = 0;
  for (int i = 0; i < b; ++i)
    for (int j = b; j < n; ++j, ++row) shapes(row, i) = shapes(row, j) = 0.5 * M_PI;
  return shapes;
}

Scenario load_emplacement(const std::string& path, int n_obstacles) {
  std::ifstream file(path);
  if (!file) throw std::invalid_argument("cannot read the emplacement data file " + path);
  const nlohmann::json data = nlohmann::json::parse(file);
  const auto& layouts = data.at("layouts");
  const std::string key = std::to_string(n_obstacles);
  if (!layouts.contains(key)) throw std::invalid_argument("no emplacement layout with " + key + " obstacles");

  const auto& robot = data.at("robot");
  const int n_links = robot.at("n_links");
  const Chain chain(n_links, robot.at("base_link"), 1.0 / n_links);
  const int n = chain.n_joints();
  const auto model = std::make_shared<MetricModel>(viscous_model(chain, robot.at("drag_ratio"), kAllComponents));
  const std::vector<double> goal_values = data.at("goal");
  require_size("goal", static_cast<Eigen::Index>(goal_values.size()), n);
  const Eigen::VectorXd goal = Eigen::Map<const Eigen::VectorXd>(goal_values.data(), n);
  const std::vector<std::vector<double>> circles = layouts.at(key);
  RowMatrix obstacles(static_cast<Eigen::Index>(circles.size()), 3);
  for (std::size_t k = 0; k < circles.size(); ++k)
    obstacles.row(static_cast<Eigen::Index>(k)) << circles[k].at(0), circles[k].at(1), circles[k].at(2);
  const std::vector<double> limits = data.at("joint_limits");
  RowMatrix joint_limits(n, 2);
  joint_limits.col(0).setConstant(limits.at(0));
  joint_limits.col(1).setConstant(limits.at(1));
  const auto world = std::make_shared<CollisionWorld>(chain, obstacles, data.at("link_radius"), joint_limits,
                                                      Pose2::Zero());

  const RowMatrix all = u_shapes(chain);
  CollisionWorld::Scratch query(*world);
  std::vector<Eigen::Index> free;
  for (Eigen::Index r = 0; r < all.rows(); ++r)
    if (world->is_valid(all.row(r).transpose(), query)) free.push_back(r);
  RowMatrix starts(static_cast<Eigen::Index>(free.size()), n);
  for (std::size_t k = 0; k < free.size(); ++k) starts.row(static_cast<Eigen::Index>(k)) = all.row(free[k]);

  ChainData state(chain);
  forward_kinematics(chain, goal, state);
  const Eigen::Matrix2d targets = hand_positions(chain, state).transpose();
  return make_scenario(n_obstacles == 0 ? "obstacle-free" : "emplacement-" + key, model, world, goal,
                       std::move(starts), targets);
}

Scenario make_scenario(std::string name, std::shared_ptr<const PerturbationModel> model,
                       std::shared_ptr<const CollisionWorld> world, Eigen::VectorXd goal, RowMatrix starts,
                       const Eigen::Matrix2d& targets) {
  if (!model) throw std::invalid_argument("model must not be null");
  if (!world) throw std::invalid_argument("world must not be null");
  const int n = model->chain().n_joints();
  if (world->chain().n_links != model->chain().n_links || world->chain().base_link != model->chain().base_link ||
      world->chain().link_length != model->chain().link_length)
    throw std::invalid_argument("world must be of the model's chain");
  require_size("goal", goal.size(), n);
  require_finite("goal", goal);
  if (starts.rows() == 0) throw std::invalid_argument("starts must have at least one row");
  require_shape("starts", starts.rows(), starts.cols(), starts.rows(), n);
  require_finite("starts", starts);
  require_finite("targets", targets);
  return Scenario{std::move(name), std::move(model), std::move(world), std::move(goal), std::move(starts), targets};
}

}  // namespace zpm
