cmake_minimum_required(VERSION 3.16)
project(imav_codec)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# imav_common for imav_strict() only: the library has no ROS headers and links no ROS library.
find_package(catkin REQUIRED COMPONENTS imav_common)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavutil)
find_package(benchmark REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES imav_codec
)

# The H.264 link: encoder, decoder, drops, colour conversion, NAL parser.
add_library(imav_codec src/h264.cc)
target_include_directories(imav_codec PUBLIC include)
target_link_libraries(imav_codec PRIVATE PkgConfig::LIBAV)
imav_strict(imav_codec)

# Synthetic moving textured video for the tests and the benchmark.
add_library(imav_codec_synthetic STATIC test/synthetic_video.cc)
target_include_directories(imav_codec_synthetic PUBLIC test)
target_link_libraries(imav_codec_synthetic PUBLIC imav_codec)
imav_strict(imav_codec_synthetic)

# Encode and decode time per frame (Google Benchmark), an ordinary executable.
add_executable(imav_codec_benchmark benchmarks/codec_benchmark.cc)
target_link_libraries(imav_codec_benchmark imav_codec_synthetic benchmark::benchmark)
imav_strict(imav_codec_benchmark)

install(TARGETS imav_codec
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/imav_codec/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(imav_codec_test test/h264_test.cc)
  # libavcodec directly too: the test asks it for the libx264 encoder itself.
  target_link_libraries(imav_codec_test imav_codec_synthetic PkgConfig::LIBAV gtest_main)
  imav_strict(imav_codec_test)
endif()
