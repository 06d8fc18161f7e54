cmake_minimum_required(VERSION 3.16)
project(ardrone_autonomy)

# The driver's messages only (the Navdata this stack reads). The workspace builds this package only
# where the driver's own ardrone_autonomy is absent: see cmake/driver_messages.cmake at the root.
find_package(catkin REQUIRED COMPONENTS message_generation std_msgs)
add_message_files(FILES Navdata.msg)
generate_messages(DEPENDENCIES std_msgs)
catkin_package(CATKIN_DEPENDS message_runtime std_msgs)
