"""Everything the analysis reads from one bag, in plain numpy form.

rosbag builds message classes from the definitions stored in the bag, so any bag with the stack's
topics reads without the workspace's message packages. Images are read raw: only the stamp in
their header is needed, and deserialising megabytes of pixels per frame would dominate the run."""
import collections
import os
import struct

import numpy as np

from .errors import InputError
from .trajectory import Trajectory

ODOMETRY = "nav_msgs/Odometry"
PNP_FRAME = "imav_msgs/PnpFrame"
POSE_COV = "geometry_msgs/PoseWithCovarianceStamped"
DETECTIONS = "imav_msgs/LandmarkDetections"
FILTER_STATUS = "imav_msgs/FilterStatus"
IMAGE = "sensor_msgs/Image"
CAMERA_INFO = "sensor_msgs/CameraInfo"
SIM_TICK = "imav_msgs/SimTick"


def _stamp_ns(header):
    return header.stamp.secs * 1_000_000_000 + header.stamp.nsecs


def _pose_arrays(pose):
    p, q = pose.position, pose.orientation
    return (p.x, p.y, p.z), (q.x, q.y, q.z, q.w)


class _PoseSeries:
    """Collects poses of one source; rejects non-finite ones and counts them."""

    def __init__(self, name):
        self.name, self.t, self.p, self.q, self.r = name, [], [], [], []
        self.cov = []  # the position block of each pose's covariance, when the poses carry one
        self.non_finite = 0

    def add(self, stamp_ns, pose, received_ns, covariance=None):
        p, q = _pose_arrays(pose)
        if not (np.all(np.isfinite(p)) and np.all(np.isfinite(q))) or np.linalg.norm(q) < 1e-6:
            self.non_finite += 1
            return
        self.t.append(stamp_ns)
        self.p.append(p)
        self.q.append(q)
        self.r.append(received_ns)
        if covariance is not None:
            self.cov.append(np.asarray(covariance, dtype=float).reshape(6, 6)[:3, :3])

    def trajectory(self):
        cov = self.cov if len(self.cov) == len(self.t) and self.cov else None
        return Trajectory(self.name, self.t, self.p, self.q, self.r, position_cov=cov)


class Landmark:
    """One landmark in one image: id, corner_valid (4,), corners_raw (4, 2) pixels, sigma_px (4,)."""

    def __init__(self, msg):
        self.id = msg.id
        self.valid = np.array([bool(v) for v in msg.corner_valid])
        self.corners = np.asarray(msg.corners_raw, dtype=float).reshape(4, 2)
        self.sigma = np.asarray(msg.sigma_px, dtype=float)


class BagData:
    def __init__(self):
        self.path = ""
        self.topics = {}                # topic -> (type, message count)
        self.ground_truth = None        # Trajectory
        self.ground_truth_frames = ("", "")
        self.pnp = {}                   # method -> Trajectory of its ok estimates
        self.pnp_frames = 0             # PnpFrame messages (images PnP processed)
        self.pnp_failures = {}          # method -> {status: count}
        self.pnp_non_finite = {}        # method -> ok estimates with a non-finite pose
        self.pnp_num_points = {}        # method -> {stamp ns: corners its ok estimate used}
        self.pnp_source = ""
        self.ekf = None                 # Trajectory or None
        self.ekf_frames = ("", "")
        self.ekf_non_finite = 0
        self.ekf_status = None          # the last FilterStatus, as a dict
        self.detections = {}            # stamp ns -> [Landmark]
        self.detection_latency = []     # seconds
        self.detector_processing_ms = []
        self.gt_corners = {}            # stamp ns -> {id: Landmark}
        self.image_stamps_ns = np.zeros(0, dtype=np.int64)
        self.image_source = ""          # the topic the images were counted on
        self.image_latency = []


def _check_topics(path, topics, names, required):
    def typed(topic, expected):
        have = topics.get(topic)
        if have and have[0] != expected:
            raise InputError(f"{path}: topic {topic} is {have[0]}, expected {expected}")
        return bool(have and have[1] > 0)

    pose_topics = sorted(t for t in topics if names.pnp_method_of(t))
    for t in pose_topics:
        typed(t, POSE_COV)
    missing = []
    if not typed(names.ground_truth, ODOMETRY):
        missing.append(f"{names.ground_truth} ({ODOMETRY})")
    has_pnp_frame = typed(names.pnp_frame, PNP_FRAME)
    has_ekf = typed(names.ekf_odom, ODOMETRY)
    if not (has_pnp_frame or pose_topics or has_ekf):
        missing.append(f"one of {names.pnp_frame} ({PNP_FRAME}), {names.pnp_pose('<method>')} ({POSE_COV}), "
                       f"{names.ekf_odom} ({ODOMETRY})")
    for t, expected in ((names.landmarks, DETECTIONS), (names.gt_corners, DETECTIONS),
                        (names.ekf_status, FILTER_STATUS), (names.front_image, IMAGE),
                        (names.front_camera_info, CAMERA_INFO), (names.sim_tick, SIM_TICK)):
        typed(t, expected)
    for t in required:
        if not topics.get(t, (None, 0))[1]:
            missing.append(f"{t} (required by --require)")
    if missing:
        held = ", ".join(f"{t} ({ty}, {n})" for t, (ty, n) in sorted(topics.items())) or "nothing"
        raise InputError(f"{path} lacks the topics the analysis needs: {'; '.join(missing)}. "
                         f"The bag holds: {held}")
    return has_pnp_frame, pose_topics


def read_bag(path, names, required=()):
    import genpy
    import rosbag

    if not os.path.exists(path):
        raise InputError(f"{path}: no such bag file")
    if not os.path.isfile(path):
        raise InputError(f"{path}: not a regular file")
    try:
        bag = rosbag.Bag(path, "r")
    except rosbag.ROSBagUnindexedException:
        raise InputError(f"{path}: not a readable ROS bag (unindexed: the recording was cut short; "
                         "`rosbag reindex` may recover it)")
    except (rosbag.ROSBagException, OSError, ValueError, struct.error) as e:
        raise InputError(f"{path}: not a readable ROS bag ({e})")
    with bag:
        if bag.get_message_count() == 0:
            raise InputError(f"{path}: the bag holds no messages")
        info = bag.get_type_and_topic_info().topics
        topics = {t: (i.msg_type, i.message_count) for t, i in info.items()}
        required = [t if t.startswith("/") else "/" + t for t in required]
        has_pnp_frame, pose_topics = _check_topics(path, topics, names, required)
        data = BagData()
        data.path, data.topics = path, topics
        try:
            _read_messages(bag, data, names, has_pnp_frame, pose_topics)
        except (rosbag.ROSBagException, genpy.DeserializationError, struct.error, ValueError) as e:
            raise InputError(f"{path}: a message could not be read ({e}); the bag may be truncated or corrupt")
    return data


def _read_messages(bag, data, names, has_pnp_frame, pose_topics):
    gt = _PoseSeries("ground_truth")
    ekf = _PoseSeries("ekf")
    pnp = {}
    failures = collections.defaultdict(collections.Counter)
    data.pnp_source = names.pnp_frame if has_pnp_frame else ", ".join(pose_topics)
    wanted = [names.ground_truth, names.ekf_odom, names.ekf_status, names.landmarks, names.gt_corners]
    wanted += [names.pnp_frame] if has_pnp_frame else pose_topics

    for topic, msg, t in bag.read_messages(topics=[w for w in wanted if w in data.topics]):
        received = t.to_nsec()
        if topic == names.ground_truth:
            gt.add(_stamp_ns(msg.header), msg.pose.pose, received)
            data.ground_truth_frames = (msg.header.frame_id, msg.child_frame_id)
        elif topic == names.ekf_odom:
            ekf.add(_stamp_ns(msg.header), msg.pose.pose, received, msg.pose.covariance)
            data.ekf_frames = (msg.header.frame_id, msg.child_frame_id)
        elif topic == names.pnp_frame:
            data.pnp_frames += 1
            stamp = _stamp_ns(msg.header)
            for est in msg.estimates:
                series = pnp.setdefault(est.method, _PoseSeries(est.method))
                if est.ok:
                    series.add(stamp, est.base_in_world.pose, received)
                    data.pnp_num_points.setdefault(est.method, {})[stamp] = est.num_points
                else:
                    failures[est.method][est.status or "failed"] += 1
        elif topic == names.ekf_status:
            data.ekf_status = {f: _plain(getattr(msg, f)) for f in msg.__slots__ if f != "header"}
        elif topic == names.landmarks:
            stamp = _stamp_ns(msg.header)
            data.detections[stamp] = [Landmark(lm) for lm in msg.landmarks]
            data.detection_latency.append((received - stamp) * 1e-9)
            data.detector_processing_ms.append(msg.processing_time_ms)
        elif topic == names.gt_corners:
            data.gt_corners[_stamp_ns(msg.header)] = {lm.id: Landmark(lm) for lm in msg.landmarks}
        else:  # a pnp/<method>/pose topic
            method = names.pnp_method_of(topic)
            series = pnp.setdefault(method, _PoseSeries(method))
            series.add(_stamp_ns(msg.header), msg.pose.pose, received)

    _read_image_stamps(bag, data, names)

    data.ground_truth = gt.trajectory()
    if len(data.ground_truth) == 0:
        raise InputError(f"{data.path}: {names.ground_truth} holds no finite pose")
    data.pnp = {m: s.trajectory() for m, s in sorted(pnp.items())}
    data.pnp_non_finite = {m: s.non_finite for m, s in sorted(pnp.items())}
    data.pnp_failures = {m: dict(failures[m]) for m in data.pnp}
    if ekf.t or ekf.non_finite:
        data.ekf = ekf.trajectory()
        data.ekf_non_finite = ekf.non_finite


def _read_image_stamps(bag, data, names):
    """Stamps of the images the camera published: from the image topic, else camera_info (one per
    image), else the simulator's ticks that carried an image. Read raw: both messages open with
    their Header (seq, stamp), and a bag of images is gigabytes of pixels nobody needs here."""
    for topic in (names.front_image, names.front_camera_info):
        if data.topics.get(topic, (None, 0))[1]:
            stamps, latency = [], []
            for _, raw, t in bag.read_messages(topics=[topic], raw=True):
                _, secs, nsecs = struct.unpack_from("<III", raw[1], 0)
                stamps.append(secs * 1_000_000_000 + nsecs)
                latency.append((t.to_nsec() - stamps[-1]) * 1e-9)
            data.image_stamps_ns, data.image_latency, data.image_source = np.asarray(stamps, np.int64), latency, topic
            return
    if data.topics.get(names.sim_tick, (None, 0))[1]:
        stamps = [_stamp_ns(m.header) for _, m, _ in bag.read_messages(topics=[names.sim_tick]) if m.image_published]
        data.image_stamps_ns, data.image_source = np.asarray(stamps, np.int64), names.sim_tick


def _plain(value):
    """A message field as JSON can hold it."""
    if hasattr(value, "to_sec"):
        return value.to_sec()
    return value
