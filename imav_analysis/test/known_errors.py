"""A flight bag whose every error is known by construction, and the numbers it must give.

Ground truth at 100 Hz along a straight line; an image (and a PnpFrame) every third sample.
- offset: every frame, position error (0.1, -0.2, 0.05) m, orientation 2 deg about z.
- alternating: error +-(0.3, 0.02, -0.4) m by frame parity; fails every fifth frame.
- ramp: error (0.01 (k + 1), 0.005, -0.002) m on frame k.
- ekf: at ground-truth stamps + 5 ms (interpolated truth), error (0.03, -0.01, 0.02) m, and one
  sample a second before the ground truth starts (unmatched).
- detector: a window on three frames of four, corners (0.3, -0.4) px off the truth; on frames
  k % 4 == 1 its last corner is marked invalid. A camera image for every frame."""
import math

import flight_bag as fb

N_GT = 300
FRAMES = fb.frame_stamps(N_GT)
N_FRAMES = len(FRAMES)
PNP_LATENCY_NS = 20_000_000
OFFSET = (0.1, -0.2, 0.05)
OFFSET_YAW_DEG = 2.0
ALTERNATING = (0.3, 0.02, -0.4)
EKF_OFFSET = (0.03, -0.01, 0.02)
CORNER_SHIFT = (0.3, -0.4)
TRUE_CORNERS = [(100.0, 50.0), (220.0, 52.0), (218.0, 170.0), (98.0, 168.0)]


def add(p, e, sign=1.0):
    return tuple(a + sign * b for a, b in zip(p, e))


def offset(k, ns):
    p, yaw = fb.truth(ns)
    return add(p, OFFSET), fb.yaw_quaternion(yaw + math.radians(OFFSET_YAW_DEG))


def alternating(k, ns):
    if k % 5 == 4:
        return None
    p, yaw = fb.truth(ns)
    return add(p, ALTERNATING, 1.0 if k % 2 == 0 else -1.0), fb.yaw_quaternion(yaw)


def ramp_error(k):
    return (0.01 * (k + 1), 0.005, -0.002)


def ramp(k, ns):
    p, yaw = fb.truth(ns)
    return add(p, ramp_error(k)), fb.yaw_quaternion(yaw)


METHODS = {"offset": offset, "alternating": alternating, "ramp": ramp}
EKF_STAMPS = [FRAMES[0] - 1_000_000_000] + [ns + 5_000_000 for ns in fb.gt_stamps(N_GT)[:-1]]


def ekf(k, ns):
    p, yaw = fb.truth(ns)
    return add(p, EKF_OFFSET), fb.yaw_quaternion(yaw)


def detected(k):
    return k % 4 != 0


def write(path, pose_topics=False):
    """pose_topics: the methods as pnp/<method>/pose topics instead of pnp/frame."""
    with fb.open_bag(path) as bag:
        fb.write_ground_truth(bag, N_GT)
        if pose_topics:
            fb.write_pose_topics(bag, FRAMES, METHODS)
        else:
            fb.write_pnp_frames(bag, FRAMES, METHODS, PNP_LATENCY_NS)
        fb.write_ekf(bag, EKF_STAMPS, ekf)
        for k, ns in enumerate(FRAMES):
            fb.write_image(bag, ns)
            fb.write_detections(bag, fb.NAMES.gt_corners, ns, [fb.landmark("window", TRUE_CORNERS)])
            seen = []
            if detected(k):
                valid = (True, True, True, k % 4 != 1)
                seen = [fb.landmark("window", [add(c, CORNER_SHIFT) for c in TRUE_CORNERS], valid)]
            fb.write_detections(bag, fb.NAMES.landmarks, ns, seen)
    return path
