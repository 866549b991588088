#include "zpm/scenario.hpp"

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
  Scenario scene;
  scene.name = n_obstacles == 0 ? "obstacle-free" : "emplacement-" + key;
  scene.drag_ratio = robot.at("drag_ratio");
  scene.model = std::make_shared<MetricConnection>(viscous_connection(chain, scene.drag_ratio, kAllComponents));
  const int n = chain.n_joints();
  const std::vector<double> goal = data.at("goal");
  if (static_cast<int>(goal.size()) != n) throw std::invalid_argument("goal has the wrong length");
  scene.goal = Eigen::Map<const Eigen::VectorXd>(goal.data(), n);
  const std::vector<std::vector<double>> circles = layouts.at(key);
  scene.obstacles.resize(static_cast<Eigen::Index>(circles.size()), 3);
  for (std::size_t k = 0; k < circles.size(); ++k)
    scene.obstacles.row(static_cast<Eigen::Index>(k)) << circles[k].at(0), circles[k].at(1), circles[k].at(2);
  const std::vector<double> limits = data.at("joint_limits");
  scene.joint_limits.resize(n, 2);
  scene.joint_limits.col(0).setConstant(limits.at(0));
  scene.joint_limits.col(1).setConstant(limits.at(1));
  scene.link_radius = data.at("link_radius");
  scene.world = std::make_shared<CollisionWorld>(chain, scene.obstacles, scene.link_radius, scene.joint_limits,
                                                 Pose2::Zero());

  const RowMatrix all = u_shapes(chain);
  CollisionWorld::Query query(*scene.world);
  std::vector<Eigen::Index> free;
  for (Eigen::Index r = 0; r < all.rows(); ++r)
    if (scene.world->is_valid(all.row(r).transpose(), query)) free.push_back(r);
  scene.starts.resize(static_cast<Eigen::Index>(free.size()), n);
  for (std::size_t k = 0; k < free.size(); ++k) scene.starts.row(static_cast<Eigen::Index>(k)) = all.row(free[k]);
  return scene;
}

}  // namespace zpm
