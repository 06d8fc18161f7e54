# ardrone_autonomy/Navdata: the interface of the AR.Drone driver's navdata message (release 1.4.1),
# field for field so that its md5sum matches a running driver's. Built here only where the
# driver's own package is absent (cmake/driver_messages.cmake). Units are the driver's.
Header header            # stamp: when the driver published; frame_id ardrone_base_link

float32 batteryPercent   # 0 empty .. 100 full

# 0 unknown, 1 inited, 2 landed, 3 flying, 4 hovering, 5 test, 6 taking off,
# 7 goto fix point (flying), 8 landing, 9 looping
uint32 state

int32 magX               # magnetometer, raw counts
int32 magY
int32 magZ
int32 pressure           # barometer, Pa
int32 temp               # temperature sensor, raw
float32 wind_speed
float32 wind_angle
float32 wind_comp_angle

float32 rotX             # roll, deg
float32 rotY             # pitch, deg
float32 rotZ             # yaw, deg
int32 altd               # ultrasound altitude, mm (the driver's source comment says cm; it sends mm)
float32 vx               # body-frame velocity from the on-board estimate, mm/s
float32 vy
float32 vz
float32 ax               # body-frame specific force, g
float32 ay
float32 az

uint8 motor1             # motor commands, 0..255
uint8 motor2
uint8 motor3
uint8 motor4

uint32 tags_count        # tags found by the on-board vision detection
uint32[] tags_type
uint32[] tags_xc
uint32[] tags_yc
uint32[] tags_width
uint32[] tags_height
float32[] tags_orientation
float32[] tags_distance

float32 tm               # the drone's own time stamp, microseconds since boot
