// Frame and topic names of the stack: the one place they are spelled.
//
// Frames follow REP-103 (SI units; body x forward, y left, z up; optical z forward, x right,
// y down) and REP-105 (world -> odom -> base_link). Ground truth lives on frames of its own so a
// wrong estimate can never hide behind it.
#pragma once

namespace imav::frames {
constexpr const char* kWorld = "world";            // ENU, fixed to the arena (arena.yaml)
constexpr const char* kOdom = "odom";              // continuous; world -> odom is the EKF's correction
constexpr const char* kBase = "base_link";         // the drone's body, as estimated
constexpr const char* kFrontCamera = "front_camera_link";       // body-aligned, at the lens
constexpr const char* kFrontCameraOptical = "front_camera_optical";  // z forward, x right, y down
constexpr const char* kBaseGroundTruth = "base_link_gt";  // the simulator's true body pose
}  // namespace imav::frames

namespace imav::topics {
// The real AR.Drone driver's interface (ardrone_autonomy), reproduced by the simulator.
constexpr const char* kCmdVel = "cmd_vel";                        // geometry_msgs/Twist, fractions
constexpr const char* kTakeoff = "ardrone/takeoff";               // std_msgs/Empty
constexpr const char* kLand = "ardrone/land";                     // std_msgs/Empty
constexpr const char* kReset = "ardrone/reset";                   // std_msgs/Empty
constexpr const char* kNavdata = "ardrone/navdata";               // imav_msgs/Navdata
constexpr const char* kImu = "ardrone/imu";                       // sensor_msgs/Imu
constexpr const char* kSonar = "ardrone/sonar_height";            // sensor_msgs/Range
constexpr const char* kFrontImage = "ardrone/front/image_raw";    // sensor_msgs/Image
constexpr const char* kFrontCameraInfo = "ardrone/front/camera_info";  // sensor_msgs/CameraInfo

// The simulator's own outputs: evaluation only, never an input of the estimate.
constexpr const char* kGroundTruth = "ground_truth/state";        // nav_msgs/Odometry
constexpr const char* kGroundTruthCorners = "ground_truth/corners";  // imav_msgs/LandmarkDetections
constexpr const char* kGroundTruthImageTime = "ground_truth/image_time";  // sensor_msgs/TimeReference:
                                                                  // an image's stamp -> its exposure
constexpr const char* kCollision = "sim/collision";               // imav_msgs/Collision
constexpr const char* kSimTick = "sim/tick";                      // imav_msgs/SimTick (lockstep)
constexpr const char* kSimAck = "sim/ack";                        // imav_msgs/SimTick (lockstep)

// The pipeline.
constexpr const char* kLandmarks = "detector/landmarks";          // imav_msgs/LandmarkDetections
constexpr const char* kDetectorDebugImage = "detector/debug_image";  // sensor_msgs/Image, lazy
constexpr const char* kPnpFrame = "pnp/frame";                    // imav_msgs/PnpFrame, every image
constexpr const char* kPnpPosePrefix = "pnp/";   // + method + "/pose": PoseWithCovarianceStamped
constexpr const char* kEkfOdom = "ekf/odom";                      // nav_msgs/Odometry
constexpr const char* kEkfStatus = "ekf/status";                  // imav_msgs/FilterStatus
constexpr const char* kEkfInnovations = "ekf/innovations";        // imav_msgs/FilterInnovation
constexpr const char* kMissionState = "mission/state";            // imav_msgs/MissionState
constexpr const char* kArenaMarkers = "arena/markers";            // visualization_msgs/MarkerArray

// The modules' common topics (imav_common/ros/module.h) and the process monitor's.
constexpr const char* kModuleAlive = "modules/alive";             // imav_msgs/ModuleAlive
constexpr const char* kModuleErrors = "modules/errors";           // imav_msgs/ModuleError
constexpr const char* kModuleHealth = "modules/health";           // imav_msgs/StackHealth
constexpr const char* kDiagnostics = "/diagnostics";              // diagnostic_msgs/DiagnosticArray
}  // namespace imav::topics
