cmake_minimum_required(VERSION 3.16)
project(imav_msgs)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs)

# Every .msg in msg/: packages add messages without editing this list.
file(GLOB _msgs RELATIVE ${PROJECT_SOURCE_DIR}/msg ${PROJECT_SOURCE_DIR}/msg/*.msg)
add_message_files(FILES ${_msgs})
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs)
