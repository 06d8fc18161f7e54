cmake_minimum_required(VERSION 3.16)
project(imav_pnp)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib geometry_msgs sensor_msgs tf2 tf2_ros
  imav_msgs imav_common)
find_package(Eigen3 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core calib3d)
find_package(nlohmann_json 3 REQUIRED)
find_package(benchmark REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES imav_pnp
  CATKIN_DEPENDS roscpp nodelet geometry_msgs sensor_msgs tf2 tf2_ros imav_msgs imav_common
)

# The ROS-free core: every PnP method behind one interface, refinement, covariance.
add_library(imav_pnp
  src/covariance.cc src/kabsch.cc src/pnp.cc src/polynomial.cc src/prepared_problem.cc
  src/refine.cc src/world_pose.cc
  src/solvers/epnp.cc src/solvers/ippe.cc src/solvers/iterative.cc src/solvers/opencv_glue.cc
  src/solvers/refined.cc src/solvers/rpnp.cc src/solvers/sqpnp.cc)
target_include_directories(imav_pnp PUBLIC include ${EIGEN3_INCLUDE_DIR} PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(imav_pnp PUBLIC imav_common PRIVATE ${OpenCV_LIBS})
imav_strict(imav_pnp)

# JSON Lines cases for pnp_solve (and its tests).
add_library(imav_pnp_json src/json_case.cc)
target_link_libraries(imav_pnp_json PUBLIC imav_pnp nlohmann_json::nlohmann_json)
imav_strict(imav_pnp_json)

add_executable(pnp_solve src/pnp_solve_main.cc)
target_link_libraries(pnp_solve imav_pnp_json)
imav_strict(pnp_solve)

# Synthetic problems (Li's planar protocol, the arena's façade) for tests and benchmarks.
add_library(imav_pnp_synthetic src/synthetic.cc)
target_link_libraries(imav_pnp_synthetic PUBLIC imav_pnp)
imav_strict(imav_pnp_synthetic)

# Glue: the nodelet.
add_library(imav_pnp_nodelets src/detections_to_problem.cc src/pnp_nodelet.cc)
target_include_directories(imav_pnp_nodelets PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(imav_pnp_nodelets imav_pnp ${catkin_LIBRARIES})
add_dependencies(imav_pnp_nodelets ${catkin_EXPORTED_TARGETS})
imav_strict(imav_pnp_nodelets)

# Benchmarks: speed (Google Benchmark) and accuracy (docs/background/pnp.md's protocols), ordinary executables.
add_executable(imav_pnp_benchmark benchmarks/pnp_benchmark.cc)
target_link_libraries(imav_pnp_benchmark imav_pnp_synthetic benchmark::benchmark)
imav_strict(imav_pnp_benchmark)
add_executable(pnp_accuracy benchmarks/pnp_accuracy.cc benchmarks/accuracy_stats.cc)
target_include_directories(pnp_accuracy PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(pnp_accuracy imav_pnp_synthetic ${OpenCV_LIBS})
imav_strict(pnp_accuracy)

install(TARGETS imav_pnp imav_pnp_json imav_pnp_nodelets pnp_solve
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/imav_pnp/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelets.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(imav_pnp_test
    test/covariance_test.cc test/degenerate_test.cc test/epnp_coplanar_test.cc test/json_case_test.cc
    test/noise_free_test.cc test/polynomial_test.cc test/kabsch_test.cc test/refine_test.cc
    test/world_pose_test.cc)
  target_link_libraries(imav_pnp_test imav_pnp_synthetic imav_pnp_json gtest_main)
  imav_strict(imav_pnp_test)

  catkin_add_gtest(pnp_solve_tool_test test/pnp_solve_tool_test.cc)
  target_compile_definitions(pnp_solve_tool_test PRIVATE PNP_SOLVE_PATH="$<TARGET_FILE:pnp_solve>")
  target_link_libraries(pnp_solve_tool_test imav_pnp_synthetic nlohmann_json::nlohmann_json gtest_main)
  add_dependencies(pnp_solve_tool_test pnp_solve)
  imav_strict(pnp_solve_tool_test)

  add_rostest_gtest(pnp_nodelet_rostest test/pnp_nodelet.test test/pnp_nodelet_rostest.cc)
  target_include_directories(pnp_nodelet_rostest PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(pnp_nodelet_rostest imav_pnp_synthetic ${catkin_LIBRARIES})
  add_dependencies(pnp_nodelet_rostest ${catkin_EXPORTED_TARGETS})
  imav_strict(pnp_nodelet_rostest)
endif()
