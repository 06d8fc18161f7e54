"""Writes small bags with the stack's topics and errors known by construction."""
import math

import genpy
import rosbag
from geometry_msgs.msg import Pose, PoseWithCovarianceStamped
from imav_msgs.msg import FilterStatus, Landmark, LandmarkDetections, PnpEstimate, PnpFrame
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Image

from imav_analysis.names import Names

NAMES = Names()
GT_PERIOD_NS = 10_000_000          # ground truth at 100 Hz
FRAME_EVERY = 3                    # an image every third ground-truth sample (33.3 Hz)
START_NS = 5_000_000_000
VELOCITY = (0.5, -0.1, 0.05)       # m/s: a straight line, so interpolated truth is exact
YAW_RATE = 0.2                     # rad/s


def stamp(ns):
    return genpy.Time(ns // 1_000_000_000, ns % 1_000_000_000)


def truth(ns):
    """Ground-truth position and yaw at time ns (a straight line at constant speed and yaw rate)."""
    t = (ns - START_NS) * 1e-9
    return (1.0 + VELOCITY[0] * t, 0.5 + VELOCITY[1] * t, 1.5 + VELOCITY[2] * t), 0.1 + YAW_RATE * t


def yaw_quaternion(yaw):
    return (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


def pose(position, quaternion):
    p = Pose()
    p.position.x, p.position.y, p.position.z = position
    p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w = quaternion
    return p


def gt_stamps(n_gt):
    return [START_NS + k * GT_PERIOD_NS for k in range(n_gt)]


def frame_stamps(n_gt):
    return gt_stamps(n_gt)[::FRAME_EVERY]


def write_ground_truth(bag, n_gt):
    for ns in gt_stamps(n_gt):
        (p, yaw) = truth(ns)
        msg = Odometry()
        msg.header.stamp, msg.header.frame_id, msg.child_frame_id = stamp(ns), "world", "base_link_gt"
        msg.pose.pose = pose(p, yaw_quaternion(yaw))
        bag.write(NAMES.ground_truth, msg, stamp(ns))


def estimate(method, ok, position=None, quaternion=None, status="ok", num_points=4):
    e = PnpEstimate()
    e.method, e.ok, e.status, e.num_points = method, ok, status, num_points
    if ok:
        e.base_in_world.pose = pose(position, quaternion)
    return e


def write_pnp_frames(bag, stamps, methods, latency_ns=0):
    """methods: {name: f(k, ns) -> None (failed) or (position, quaternion)}; one PnpFrame per stamp."""
    for k, ns in enumerate(stamps):
        msg = PnpFrame()
        msg.header.stamp, msg.header.frame_id = stamp(ns), "world"
        for name, f in methods.items():
            result = f(k, ns)
            msg.estimates.append(estimate(name, False, status="too few points") if result is None
                                 else estimate(name, True, *result))
        bag.write(NAMES.pnp_frame, msg, stamp(ns + latency_ns))


def write_pose_topics(bag, stamps, methods):
    for k, ns in enumerate(stamps):
        for name, f in methods.items():
            result = f(k, ns)
            if result is None:
                continue
            msg = PoseWithCovarianceStamped()
            msg.header.stamp, msg.header.frame_id = stamp(ns), "world"
            msg.pose.pose = pose(*result)
            bag.write(NAMES.pnp_pose(name), msg, stamp(ns))


def write_ekf(bag, stamps, f, covariance=None):
    """f(k, ns) -> (position, quaternion); covariance(k, ns) -> the 36 values of pose.covariance."""
    for k, ns in enumerate(stamps):
        msg = Odometry()
        msg.header.stamp, msg.header.frame_id, msg.child_frame_id = stamp(ns), "world", "base_link"
        msg.pose.pose = pose(*f(k, ns))
        if covariance is not None:
            msg.pose.covariance = list(covariance(k, ns))
        bag.write(NAMES.ekf_odom, msg, stamp(ns))
    status = FilterStatus()
    status.header.stamp, status.state = stamp(stamps[-1]), FilterStatus.RUNNING
    bag.write(NAMES.ekf_status, status, stamp(stamps[-1]))


def landmark(lid, corners, valid=(True, True, True, True), sigma=0.5):
    lm = Landmark()
    lm.id, lm.score = lid, 1.0
    lm.corner_valid = list(valid)
    lm.corners_raw = [c for uv in corners for c in uv]
    lm.corners_undistorted = list(lm.corners_raw)
    lm.sigma_px = [sigma] * 4
    return lm


def write_detections(bag, topic, ns, landmarks):
    msg = LandmarkDetections()
    msg.header.stamp, msg.header.frame_id = stamp(ns), "front_camera_optical"
    msg.image_width, msg.image_height = 640, 360
    msg.landmarks = landmarks
    bag.write(topic, msg, stamp(ns))


def write_image(bag, ns, latency_ns=0):
    img = Image()
    img.header.stamp, img.header.frame_id = stamp(ns), "front_camera_optical"
    img.height, img.width, img.encoding, img.step = 1, 1, "rgb8", 3
    img.data = bytes([10, 20, 30])
    bag.write(NAMES.front_image, img, stamp(ns + latency_ns))


def open_bag(path):
    return rosbag.Bag(str(path), "w")
