# Lockstep handshake. The simulator publishes a tick on sim/tick after the sensor data of a
# control period; it advances only when sim/ack carries the same stamp back.
std_msgs/Header header
bool image_published      # this tick carried a camera image (false when none arrived: cut, late, lost)
time image_stamp          # the stamp of the newest image of the period (as published), when one was
