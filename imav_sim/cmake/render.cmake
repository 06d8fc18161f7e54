# The front camera renderer (include/imav_sim/renderer.h, implemented with OSMesa/llvmpipe), its
# tests, its benchmark and the render_view tool. Included by imav_sim's CMakeLists.txt.

add_library(imav_sim_render
  src/render/distortion_map.cc
  src/render/view_regions.cc
  src/render/osmesa_renderer.cc
  src/render/scene_mesh.cc
  src/render/sensor_noise.cc
  src/render/shutter_remap.cc)
target_include_directories(imav_sim_render PUBLIC include ${EIGEN3_INCLUDE_DIR})
target_link_libraries(imav_sim_render PUBLIC imav_common PRIVATE PkgConfig::OSMESA)
imav_strict(imav_sim_render)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  # The remap's baseline is SSSE3 (pmaddubsw, pshufb; DistortionMap::Build refuses a CPU without
  # it); its AVX2 path is compiled per function and chosen at run time.
  set_source_files_properties(src/render/distortion_map.cc src/render/shutter_remap.cc PROPERTIES COMPILE_OPTIONS -mssse3)
endif()

# render_view: writes the view from a body pose as PNG (OpenCV) or PPM, for eyes and test images.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
add_executable(render_view src/render/render_view_main.cc)
target_include_directories(render_view PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(render_view imav_sim_render ${OpenCV_LIBS})
imav_strict(render_view)

find_package(benchmark REQUIRED)
add_executable(imav_sim_render_benchmark benchmarks/render_benchmark.cc)
target_link_libraries(imav_sim_render_benchmark imav_sim_render benchmark::benchmark)
imav_strict(imav_sim_render_benchmark)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(imav_sim_render_test
    test/render_corner_measure.cc
    test/render_corners_test.cc
    test/render_distortion_map_test.cc
    test/render_view_regions_test.cc
    test/render_scene_test.cc
    test/render_shutter_test.cc)
  target_link_libraries(imav_sim_render_test imav_sim_render imav_sim gtest_main)  # imav_sim: the corner truth
  imav_strict(imav_sim_render_test)
endif()
