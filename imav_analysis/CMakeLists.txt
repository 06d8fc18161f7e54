cmake_minimum_required(VERSION 3.16)
project(imav_analysis)

# A Python tool: no C++ here (the arena and camera come from imav_common's imav_arena_json). The module goes on the devel space's Python path, the scripts on
# rosrun's; the tests run with python3-pytest (catkin 0.8 has no pytest macro).
find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

catkin_install_python(PROGRAMS scripts/imav_analyze scripts/imav_nees DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # The tests write bags with imav_msgs' generated Python classes. The devel space's Python path is
  # given explicitly: catkin caches the test environment at the first configure, before that folder
  # exists, and then leaves it out of PYTHONPATH.
  # They read the arena and camera through imav_common's imav_arena_json (config.py).
  set(_analysis_test_deps)
  foreach(_target imav_msgs_generate_messages_py imav_arena_json)
    if(TARGET ${_target})
      list(APPEND _analysis_test_deps ${_target})
    endif()
  endforeach()
  if(_analysis_test_deps)
    set(_analysis_test_deps DEPENDENCIES ${_analysis_test_deps})
  endif()
  catkin_run_tests_target("pytest" analysis "pytest-analysis.xml"
    COMMAND "env PYTHONPATH=${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_PYTHON_DESTINATION} /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-analysis.xml"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    ${_analysis_test_deps})
endif()
