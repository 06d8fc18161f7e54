cmake_minimum_required(VERSION 3.16)
project(imav_imagery)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Independent of the code it tests: no imav_common (arena, camera model), no imav_sim (renderer),
# no OpenGL. test/independence_test.cc checks the built library and tool for it.
find_package(catkin REQUIRED COMPONENTS imav_codec)
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES imav_imagery imav_imagery_h264
  DEPENDS OpenCV
)

# The stack's configuration files, read by the tool with the generator's own readers.
set(IMAV_IMAGERY_CONFIG_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../src/imav_common/config)

function(imagery_strict target)
  target_compile_features(${target} PUBLIC cxx_std_17)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
endfunction()

add_library(imav_imagery src/config.cc src/lens.cc src/rasteriser.cc src/textures.cc src/camera_effects.cc
  src/generator.cc)
target_include_directories(imav_imagery PUBLIC include ${EIGEN3_INCLUDE_DIR} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(imav_imagery PUBLIC ${OpenCV_LIBS} PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
target_compile_definitions(imav_imagery PUBLIC IMAV_IMAGERY_CONFIG_DIR="${IMAV_IMAGERY_CONFIG_DIR}")
imagery_strict(imav_imagery)

# The H.264 round trip (imav_codec), apart: the generator links no codec.
add_library(imav_imagery_h264 src/h264_round_trip.cc)
target_link_libraries(imav_imagery_h264 PUBLIC imav_imagery PRIVATE imav_codec)
imagery_strict(imav_imagery_h264)

add_executable(imav_imagery_tool src/imagery_main.cc)
set_target_properties(imav_imagery_tool PROPERTIES OUTPUT_NAME imav_imagery)
target_link_libraries(imav_imagery_tool imav_imagery)
imagery_strict(imav_imagery_tool)

install(TARGETS imav_imagery imav_imagery_h264
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS imav_imagery_tool RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(imav_imagery_test test/imagery_test.cc)
  target_link_libraries(imav_imagery_test imav_imagery yaml-cpp gtest_main)
  imagery_strict(imav_imagery_test)

  # Independence: what the library and the tool load, and what their sources include.
  catkin_add_gtest(imav_imagery_independence_test test/independence_test.cc)
  target_compile_definitions(imav_imagery_independence_test PRIVATE
    IMAGERY_LIBRARY="$<TARGET_FILE:imav_imagery>" IMAGERY_TOOL="$<TARGET_FILE:imav_imagery_tool>"
    IMAGERY_H264_LIBRARY="$<TARGET_FILE:imav_imagery_h264>"
    IMAGERY_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(imav_imagery_independence_test gtest_main)
  add_dependencies(imav_imagery_independence_test imav_imagery imav_imagery_tool imav_imagery_h264)
  imagery_strict(imav_imagery_independence_test)
endif()
