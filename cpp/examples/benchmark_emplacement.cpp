// ZPM-RRT beside OMPL's RRT in ompl::tools::Benchmark on an emplacement scene;
// writes OMPL's benchmark log (readable by ompl_benchmark_statistics.py).
//
//   benchmark_emplacement [data.json] [n_obstacles] [runs] [seconds] [log file]
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/tools/benchmark/Benchmark.h>

#include <ompl/util/Console.h>

#include <cstdio>
#include <string>

#include "zpm/planar/scenario.hpp"
#include "zpm/planning/ompl_space.hpp"
#include "zpm/planning/zpm_rrt.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

int main(int argc, char** argv) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const std::string path = argc > 1 ? argv[1] : ZPM_DATA_DIR "/emplacement.json";
  const int n_obstacles = argc > 2 ? std::stoi(argv[2]) : 3;
  const unsigned runs = argc > 3 ? std::stoul(argv[3]) : 30;
  const double seconds = argc > 4 ? std::stod(argv[4]) : 10.0;
  const std::string log = argc > 5 ? argv[5] : "emplacement-benchmark.log";
  const zpm::Scenario scene = zpm::load_emplacement(path, n_obstacles);

  og::SimpleSetup setup(zpm::make_space_information(scene.world, 0));
  zpm::define_problem(*setup.getProblemDefinition(), scene.goal, scene.starts);

  ompl::tools::Benchmark benchmark(setup, scene.name);
  benchmark.addPlanner(std::make_shared<zpm::ZPMRRT>(setup.getSpaceInformation(), scene.model));
  benchmark.addPlanner(std::make_shared<og::RRT>(setup.getSpaceInformation()));
  ompl::tools::Benchmark::Request request(seconds, 4096.0, runs);
  request.displayProgress = false;
  request.simplify = false;  // OMPL's simplifier would move ZPM-RRT's path off the manifold
  benchmark.benchmark(request);
  if (!benchmark.saveResultsToFile(log.c_str())) return 1;
  std::printf("wrote %s (%u runs per planner, %.1f s each at most)\n", log.c_str(), runs, seconds);
  return 0;
}
