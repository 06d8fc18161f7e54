cmake_minimum_required(VERSION 3.16)
project(imav_launch)

find_package(catkin REQUIRED)
catkin_package()

if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  find_package(rostest REQUIRED)
  # Every launch file is checked (packages, nodes, arguments), so none rots unnoticed.
  roslaunch_add_file_check(mission.launch)
  roslaunch_add_file_check(drone.launch)
  roslaunch_add_file_check(rviz.launch)  # scripts/setup.sh installs rviz
  # End to end: the whole stack flies the mission; each test judges the result JSON.
  add_rostest(test/mission_default.test)
  add_rostest(test/mission_camera_cut.test)
  add_rostest(test/mission_dark.test)
  # Lockstep: two live flights with one seed are identical.
  add_rostest(test/mission_repeat.test)
  add_rostest(test/mission_repeat_no_latency.test)
  add_rostest(test/mission_repeat_ardrone2.test)
  # A stack reset (every module's ~reset) flies a seed as a fresh launch does.
  add_rostest(test/mission_reset_repeat.test)
  # The modules and the process monitor: a stopped, restarted, frozen and stalled detector, and a
  # lost EKF recovered on the mission's request.
  add_rostest(test/module_stop_detector.test)
  add_rostest(test/module_restart_detector.test)
  add_rostest(test/module_freeze_detector.test)
  add_rostest(test/module_stall_detector.test)
  add_rostest(test/mission_ekf_recover.test)
  # Software in the loop: drone.launch (the real drone's stack) flies the free-running simulator
  # in the driver's format; only the test reads ground truth (about 40 s; the two failsafes 15-30 s).
  add_rostest(test/drone_sitl.test)
  # Its safety gate on the same simulator: take-off outside the fence, navdata lost in flight.
  add_rostest(test/drone_geofence.test)
  add_rostest(test/drone_watchdog.test)
  # The default stack cannot be reached from another network namespace; the opened one can.
  catkin_run_tests_target("pytest" network_exposure "pytest-network_exposure.xml"
    COMMAND "/usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test/network_exposure --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-network_exposure.xml"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()
