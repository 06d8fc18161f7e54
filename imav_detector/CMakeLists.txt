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

# The ROS-free core: colour and shape filters, subpixel corners, input conversion, JSON.
add_library(imav_detector
  src/detector_options.cc src/opponent_colour.cc src/quad.cc src/colour_filter.cc src/shape_filter.cc
  src/edge_refiner.cc src/landmark_detector.cc src/image_conversion.cc src/detection_json.cc
  src/debug_drawing.cc)
target_include_directories(imav_detector PUBLIC include ${EIGEN3_INCLUDE_DIR} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(imav_detector PUBLIC imav_common ${OpenCV_LIBS} PRIVATE nlohmann_json::nlohmann_json)
imav_strict(imav_detector)

add_executable(detect_landmarks src/detect_landmarks_main.cc)
target_link_libraries(detect_landmarks imav_detector)
imav_strict(detect_landmarks)

# Glue: message conversions and the nodelet.
add_library(imav_detector_nodelets src/camera_info_conversion.cc src/landmark_msg_conversion.cc
  src/detector_nodelet.cc)
target_include_directories(imav_detector_nodelets PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(imav_detector_nodelets imav_detector ${catkin_LIBRARIES})
add_dependencies(imav_detector_nodelets ${catkin_EXPORTED_TARGETS})
imav_strict(imav_detector_nodelets)

install(TARGETS imav_detector imav_detector_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS detect_landmarks RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelets.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
