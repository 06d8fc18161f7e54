cmake_minimum_required(VERSION 3.16)
project(imav_detector)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib sensor_msgs cv_bridge imav_msgs imav_common)
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json 3 REQUIRED)
find_package(benchmark REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES imav_detector
  CATKIN_DEPENDS roscpp nodelet sensor_msgs cv_bridge imav_msgs imav_common
  DEPENDS OpenCV
)

# The ROS-free core: colour filter, frame structure, subpixel corners, input conversion, JSON.
add_library(imav_detector
  src/detector_options.cc src/opponent_colour.cc src/quad.cc src/colour_filter.cc
  src/edge_refiner.cc src/landmark_detector.cc src/image_conversion.cc src/detection_json.cc
  src/debug_drawing.cc)
target_include_directories(imav_detector PUBLIC include ${EIGEN3_INCLUDE_DIR} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(imav_detector PUBLIC imav_common ${OpenCV_LIBS} PRIVATE nlohmann_json::nlohmann_json)
imav_strict(imav_detector)

add_executable(detect_landmarks src/detect_landmarks_main.cc)
target_link_libraries(detect_landmarks imav_detector)
imav_strict(detect_landmarks)

# Glue: message conversions and the nodelet.
add_library(imav_detector_nodelets src/camera_info_conversion.cc src/detector_nodelet.cc)
target_include_directories(imav_detector_nodelets PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(imav_detector_nodelets imav_detector ${catkin_LIBRARIES})
add_dependencies(imav_detector_nodelets ${catkin_EXPORTED_TARGETS})
imav_strict(imav_detector_nodelets)

install(TARGETS imav_detector imav_detector_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS detect_landmarks RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelets.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# Speed: one core, rendered 640x360 frames (the renderer is imav_sim's).
if(TARGET imav_sim_render)
  add_executable(imav_detector_benchmark benchmarks/detector_benchmark.cc test/rendered_scenes.cc)
  target_include_directories(imav_detector_benchmark PRIVATE test)
  target_link_libraries(imav_detector_benchmark imav_detector imav_sim_render benchmark::benchmark)
  imav_strict(imav_detector_benchmark)
endif()

# The detector on imav_imagery's independent pictures: the grading shared by the CI test and the
# report tool (per-condition tables, docs/results/detector_imagery.md).
if(TARGET imav_imagery)
  add_library(imav_detector_imagery_eval STATIC test/imagery_eval.cc test/imagery_sets.cc)
  target_include_directories(imav_detector_imagery_eval PUBLIC test)
  target_link_libraries(imav_detector_imagery_eval PUBLIC imav_detector imav_imagery imav_imagery_h264)
  imav_strict(imav_detector_imagery_eval)
  # Speed at 640x360 and 1280x720 on the independent pictures (one core).
  add_executable(imav_detector_imagery_benchmark benchmarks/imagery_benchmark.cc)
  target_link_libraries(imav_detector_imagery_benchmark imav_detector_imagery_eval benchmark::benchmark)
  imav_strict(imav_detector_imagery_benchmark)
  add_executable(imav_detector_imagery_report test/imagery_report_main.cc)
  target_link_libraries(imav_detector_imagery_report imav_detector_imagery_eval)
  imav_strict(imav_detector_imagery_report)
endif()

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # imav_sim's OSMesa renderer draws the test scenes (test_depend only).
  find_package(imav_sim REQUIRED)
  if(NOT TARGET imav_sim_render)
    message(FATAL_ERROR "imav_detector's tests need imav_sim's imav_sim_render target: build imav_sim in this workspace")
  endif()

  catkin_add_gtest(imav_detector_test test/options_and_quad_test.cc test/image_conversion_test.cc
    test/detector_input_test.cc)
  target_link_libraries(imav_detector_test imav_detector nlohmann_json::nlohmann_json gtest_main)
  target_compile_definitions(imav_detector_test PRIVATE IMAV_DETECTOR_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  imav_strict(imav_detector_test)

  catkin_add_gtest(imav_detector_render_test test/rendered_detection_test.cc test/rendered_scenes.cc)
  target_include_directories(imav_detector_render_test PRIVATE test)
  target_link_libraries(imav_detector_render_test imav_detector imav_sim_render gtest_main)
  imav_strict(imav_detector_render_test)

  catkin_add_gtest(imav_detector_cli_test test/detect_landmarks_cli_test.cc test/rendered_scenes.cc)
  target_include_directories(imav_detector_cli_test PRIVATE test)
  target_compile_definitions(imav_detector_cli_test PRIVATE DETECT_LANDMARKS_BIN="$<TARGET_FILE:detect_landmarks>")
  target_link_libraries(imav_detector_cli_test imav_detector imav_sim_render nlohmann_json::nlohmann_json
    ${OpenCV_LIBS} gtest_main)
  add_dependencies(imav_detector_cli_test detect_landmarks)
  imav_strict(imav_detector_cli_test)

  # issue #19's thresholds on imav_imagery's pictures, fixed seeds.
  if(TARGET imav_detector_imagery_eval)
    catkin_add_gtest(imav_detector_imagery_test test/imagery_detection_test.cc)
    target_link_libraries(imav_detector_imagery_test imav_detector_imagery_eval gtest_main)
    imav_strict(imav_detector_imagery_test)
  endif()

  add_rostest_gtest(detector_nodelet_rostest test/detector_nodelet.test test/detector_nodelet_rostest.cc
    test/rendered_scenes.cc)
  target_include_directories(detector_nodelet_rostest PRIVATE test ${catkin_INCLUDE_DIRS})
  target_link_libraries(detector_nodelet_rostest imav_detector imav_sim_render ${catkin_LIBRARIES})
  add_dependencies(detector_nodelet_rostest imav_detector_nodelets ${catkin_EXPORTED_TARGETS})
  imav_strict(detector_nodelet_rostest)
endif()
