"""Frame and topic names, read from imav_common/names.h: the stack spells them in one place only."""
import os
import re

from .errors import InputError

_NAMESPACE = re.compile(r"namespace\s+imav::(\w+)\s*\{(.*?)\}", re.S)
_CONSTANT = re.compile(r'constexpr\s+const\s+char\s*\*\s*(k\w+)\s*=\s*"([^"]*)"')


def default_names_header():
    import rospkg  # only here: tests and callers may pass the header themselves

    try:
        root = rospkg.RosPack().get_path("imav_common")
    except rospkg.ResourceNotFound:
        raise InputError("package imav_common is not on ROS_PACKAGE_PATH (source the workspace's "
                         "devel/setup.bash); it holds names.h")
    return os.path.join(root, "include", "imav_common", "names.h")


def parse_names(text):
    """{namespace: {constant: value}}, e.g. names["topics"]["kGroundTruth"] == "ground_truth/state"."""
    names = {}
    for ns, body in _NAMESPACE.findall(text):
        names.setdefault(ns, {}).update(dict(_CONSTANT.findall(body)))
    return names


class Names:
    """The names the analysis reads, as bag topics ("/" + optional namespace + name)."""

    _TOPICS = {
        "ground_truth": "kGroundTruth",
        "gt_corners": "kGroundTruthCorners",
        "landmarks": "kLandmarks",
        "pnp_frame": "kPnpFrame",
        "pnp_pose_prefix": "kPnpPosePrefix",
        "ekf_odom": "kEkfOdom",
        "ekf_status": "kEkfStatus",
        "front_image": "kFrontImage",
        "front_camera_info": "kFrontCameraInfo",
        "sim_tick": "kSimTick",
    }

    def __init__(self, header_path=None, namespace=""):
        path = header_path or default_names_header()
        try:
            with open(path, encoding="utf-8") as f:
                parsed = parse_names(f.read())
        except OSError as e:
            raise InputError(f"cannot read the names header {path}: {e.strerror}")
        topics = parsed.get("topics", {})
        frames = parsed.get("frames", {})
        missing = [c for c in self._TOPICS.values() if c not in topics] + \
                  [c for c in ("kWorld",) if c not in frames]
        if missing:
            raise InputError(f"{path} does not define {', '.join(missing)}")
        prefix = "/" + namespace.strip("/") + "/" if namespace.strip("/") else "/"
        for attr, const in self._TOPICS.items():
            setattr(self, attr, prefix + topics[const])
        self.world_frame = frames["kWorld"]

    def pnp_pose(self, method):
        return f"{self.pnp_pose_prefix}{method}/pose"

    def pnp_method_of(self, topic):
        """The method name if `topic` is a pnp/<method>/pose topic, else None."""
        if topic.startswith(self.pnp_pose_prefix) and topic.endswith("/pose"):
            method = topic[len(self.pnp_pose_prefix):-len("/pose")]
            if method and "/" not in method:
                return method
        return None
