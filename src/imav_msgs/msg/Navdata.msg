# The AR.Drone's navdata as ardrone_autonomy reports it (a subset: its message is not packaged
# in Debian). Units are the driver's, not SI: degrees, millimetres, mm/s, g.
uint8 UNKNOWN=0
uint8 INITED=1
uint8 LANDED=2
uint8 FLYING=3
uint8 HOVERING=4
uint8 TEST=5
uint8 TAKING_OFF=6
uint8 GOTO_FIX_POINT=7
uint8 LANDING=8
uint8 LOOPING=9
uint8 CRASHED=10   # ours: the flight ended in a hard crash (the driver reports this as an emergency)

std_msgs/Header header   # frame_id base_link; stamp: the moment the values describe
uint8 state
float32 batteryPercent
float32 rotX             # roll, deg
float32 rotY             # pitch, deg
float32 rotZ             # yaw, deg
int32 altd               # ultrasound altitude, mm
float32 vx               # body-frame velocity estimated on board, mm/s
float32 vy
float32 vz
float32 ax               # body-frame specific force, g
float32 ay
float32 az
