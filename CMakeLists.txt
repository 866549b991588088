cmake_minimum_required(VERSION 3.18)
project(zpm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

# scikit-build-core sets SKBUILD: the wheel needs only the module; a plain CMake
# build (make test) builds the C++ tests instead.
if(SKBUILD)
  set(_zpm_default_python ON)
  set(_zpm_default_tests OFF)
else()
  set(_zpm_default_python OFF)
  set(_zpm_default_tests ON)
endif()
option(ZPM_BUILD_PYTHON "Build the pybind11 module zpm._core" ${_zpm_default_python})
option(ZPM_BUILD_TESTS "Build the GoogleTest suite (ctest)" ${_zpm_default_tests})
option(ZPM_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(ZPM_SANITIZE)
  # Eigen switches to its own offset-pointer aligned malloc under ASan; OMPL
  # from Debian (not instrumented) frees Eigen storage with plain free(). Both
  # mallocs align to 16 bytes, so keep Eigen on malloc as OMPL's build does.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
option(ZPM_TSAN "Build everything with ThreadSanitizer" OFF)
if(ZPM_TSAN)
  if(ZPM_SANITIZE)
    message(FATAL_ERROR "ZPM_TSAN and ZPM_SANITIZE exclude each other: build them in separate trees")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# The tests' and the bindings' own code is thin: under the sanitizers they
# compile at -O0 (half the time they take at -O1) and as unity builds, where
# parsing the same Eigen, OMPL and pybind11 headers once per batch instead of
# once per file cuts their compile time by 2-3x (measured: the bindings 370 ->
# 126 CPU-s, the tests 450 -> 250). The core keeps the build type's level,
# where the tests spend their time; as a unity build it compiled no faster.
function(zpm_thin_code target)
  if(ZPM_SANITIZE OR ZPM_TSAN)
    target_compile_options(${target} PRIVATE -O0)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON)
  endif()
endfunction()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(urdfdom REQUIRED)
# qhull (reentrant), for the convex hulls of collision meshes: Debian ships no CMake config for it.
find_library(QHULL_R_LIBRARY qhull_r REQUIRED)
find_path(QHULL_INCLUDE_DIR libqhull_r/qhull_ra.h REQUIRED)

add_library(zpm_core STATIC
  cpp/src/math/null_space.cpp
  cpp/src/math/range.cpp
  cpp/src/math/se3.cpp
  cpp/src/math/substeps.cpp
  cpp/src/planar/chain.cpp
  cpp/src/planar/collision_world.cpp
  cpp/src/planar/hand_task.cpp
  cpp/src/planar/perturbation_model.cpp
  cpp/src/planar/scenario.cpp
  cpp/src/spatial/collision_shape.cpp
  cpp/src/spatial/spatial_collision_world.cpp
  cpp/src/spatial/spatial_model.cpp
  cpp/src/spatial/frame_task.cpp
  cpp/src/spatial/spatial_tree.cpp
  cpp/src/spatial/urdf_robot.cpp
  cpp/src/manifold/brackets.cpp
  cpp/src/manifold/metric_connection.cpp
  cpp/src/manifold/perturbation_map.cpp
  cpp/src/manifold/shape_validity.cpp
  cpp/src/manifold/task_goal.cpp
  cpp/src/manifold/task_landing.cpp
  cpp/src/manifold/task_map.cpp
  cpp/src/manifold/zero_perturbation_step.cpp
  cpp/src/manifold/zpm_connector.cpp
  cpp/src/manifold/zpm_singularity.cpp
  cpp/src/manifold/zpm_steering.cpp
  cpp/src/planning/ompl_space.cpp
  cpp/src/planning/parameters.cpp
  cpp/src/planning/task_goal_region.cpp
  cpp/src/planning/planning.cpp
  cpp/src/planning/zpm_path_optimization.cpp
  cpp/src/planning/zpm_rrt.cpp
  cpp/src/planning/zpm_rrt_star.cpp
  cpp/src/planning/zpm_smoothing.cpp
)
target_include_directories(zpm_core PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/cpp/include
  ${OMPL_INCLUDE_DIRS})
target_include_directories(zpm_core PRIVATE ${urdfdom_INCLUDE_DIRS} ${QHULL_INCLUDE_DIR})
target_link_libraries(zpm_core PUBLIC Eigen3::Eigen fcl ${OMPL_LIBRARIES}
                      PRIVATE nlohmann_json::nlohmann_json ${urdfdom_LIBRARIES} ${QHULL_R_LIBRARY})
target_compile_options(zpm_core PRIVATE -Wall -Wextra)

if(ZPM_BUILD_PYTHON)
  find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(_core cpp/bindings/module.cpp
                      cpp/bindings/planar/bind_models.cpp cpp/bindings/planar/bind_collision.cpp
                      cpp/bindings/planar/bind_scenarios.cpp cpp/bindings/spatial/bind_spatial.cpp
                      cpp/bindings/spatial/bind_spatial_collision.cpp cpp/bindings/planning/bind_planning.cpp
                      cpp/bindings/manifold/bind_tasks.cpp)
  target_include_directories(_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpp/bindings)
  target_link_libraries(_core PRIVATE zpm_core)
  zpm_thin_code(_core)
  install(TARGETS _core LIBRARY DESTINATION zpm)
endif()

set(ZPM_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/python/zpm/planar/data)

# zpm_bench: built with the tests, and shipped in the wheel (zpm bench runs it)
# wherever Google Benchmark is installed.
if(ZPM_BUILD_TESTS)
  find_package(benchmark REQUIRED)
else()
  find_package(benchmark QUIET)
endif()
if(benchmark_FOUND)
  add_executable(zpm_bench bench/zpm_bench.cpp)
  target_link_libraries(zpm_bench PRIVATE zpm_core benchmark::benchmark)
  target_compile_definitions(zpm_bench PRIVATE ZPM_DATA_DIR="${ZPM_DATA_DIR}")
  if(ZPM_BUILD_PYTHON)
    install(TARGETS zpm_bench RUNTIME DESTINATION zpm)
  endif()
endif()

if(ZPM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_executable(zpm_tests
    tests/cpp/test_se2.cpp
    tests/cpp/test_se3.cpp
    tests/cpp/test_spatial_tree.cpp
    tests/cpp/test_metric_connection.cpp
    tests/cpp/test_spatial_planning.cpp
    tests/cpp/test_spatial_model.cpp
    tests/cpp/test_spatial_collision.cpp
    tests/cpp/test_chain.cpp
    tests/cpp/test_perturbation_model.cpp
    tests/cpp/test_null_space.cpp
    tests/cpp/test_base_integration.cpp
    tests/cpp/test_brackets.cpp
    tests/cpp/test_collision_world.cpp
    tests/cpp/test_kd_tree.cpp
    tests/cpp/test_zpm_rrt.cpp
    tests/cpp/test_zpm_rrt_star.cpp
    tests/cpp/test_zpm_connector.cpp
    tests/cpp/test_zero_perturbation_step.cpp
    tests/cpp/test_zpm_singularity.cpp
    tests/cpp/test_argument_checks.cpp
    tests/cpp/test_task_map.cpp
  )
  target_link_libraries(zpm_tests PRIVATE zpm_core GTest::gtest_main)
  zpm_thin_code(zpm_tests)
  target_compile_definitions(zpm_tests PRIVATE ZPM_DATA_DIR="${ZPM_DATA_DIR}")
  include(GoogleTest)
  gtest_discover_tests(zpm_tests)

  # Its own binary, so that make tsan compiles only it beside the core.
  add_executable(zpm_thread_tests tests/cpp/test_threads.cpp)
  target_link_libraries(zpm_thread_tests PRIVATE zpm_core GTest::gtest_main)
  zpm_thin_code(zpm_thread_tests)
  target_compile_definitions(zpm_thread_tests PRIVATE ZPM_DATA_DIR="${ZPM_DATA_DIR}")
  gtest_discover_tests(zpm_thread_tests)

  add_executable(zpm_allocation_tests tests/cpp/test_allocation.cpp)
  target_link_libraries(zpm_allocation_tests PRIVATE zpm_core GTest::gtest_main)
  zpm_thin_code(zpm_allocation_tests)
  target_compile_definitions(zpm_allocation_tests PRIVATE ZPM_DATA_DIR="${ZPM_DATA_DIR}")
  gtest_discover_tests(zpm_allocation_tests)

  foreach(example plan_emplacement plan_hand_goal benchmark_emplacement)
    add_executable(${example} cpp/examples/${example}.cpp)
    target_link_libraries(${example} PRIVATE zpm_core)
    target_compile_definitions(${example} PRIVATE ZPM_DATA_DIR="${ZPM_DATA_DIR}")
  endforeach()
  add_test(NAME example.plan_emplacement COMMAND plan_emplacement ${ZPM_DATA_DIR}/emplacement.json 3 20)
  add_test(NAME example.plan_hand_goal COMMAND plan_hand_goal ${ZPM_DATA_DIR}/emplacement.json 3 20)
  add_test(NAME example.benchmark_emplacement
           COMMAND benchmark_emplacement ${ZPM_DATA_DIR}/emplacement.json 1 2 5 ${CMAKE_CURRENT_BINARY_DIR}/benchmark.log)

  # The benchmark binary, run once at a tiny size so that it cannot rot.
  add_test(NAME bench.smoke COMMAND zpm_bench --benchmark_min_time=0.001 --planning_seeds=1 --planning_time_limit=5
                                 --connection_pairs=5)
endif()
