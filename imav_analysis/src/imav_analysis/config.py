"""The shared arena, camera and mount files (imav_common/config), as imav_common's C++ loaders
read them: through imav_arena_json (src/imav_common/src/arena_json_main.cc), which writes what
imav::LoadArena, LoadCameraInfoYaml and LoadCameraMount loaded, checks included, and serves
CameraModel::ProjectWithJacobian. Nothing here derives corners or projects again."""
import json
import os
import shutil
import subprocess

import numpy as np

from .errors import InputError

TOOL = "imav_arena_json"


def default_config_path(name):
    import rospkg

    try:
        return os.path.join(rospkg.RosPack().get_path("imav_common"), "config", name)
    except rospkg.ResourceNotFound:
        raise InputError("package imav_common is not on ROS_PACKAGE_PATH (source the workspace's "
                         f"devel/setup.bash) and no path was given for {name}")


def tool_path():
    """$IMAV_ARENA_JSON, or imav_common's imav_arena_json in the sourced workspaces."""
    explicit = os.environ.get("IMAV_ARENA_JSON")
    if explicit:
        return explicit
    try:
        from catkin.find_in_workspaces import find_in_workspaces

        found = find_in_workspaces(["libexec"], project="imav_common", path=TOOL, first_match_only=True)
    except ImportError:
        found = []
    found = found or [p for p in [shutil.which(TOOL)] if p]
    if not found:
        raise InputError(f"{TOOL} (imav_common) is not built or its workspace is not sourced "
                         "(source devel/setup.bash, or set IMAV_ARENA_JSON)")
    return found[0]


def _run(args):
    try:
        done = subprocess.run([tool_path()] + args, capture_output=True, text=True, check=False)
    except OSError as e:
        raise InputError(f"cannot run {TOOL}: {e.strerror}")
    if done.returncode != 0:
        raise InputError(done.stderr.strip() or f"{TOOL} failed with status {done.returncode}")
    return json.loads(done.stdout)


class Arena:
    """The façade x and the frames' outer corners (world, Corner order), as imav::LoadArena has them."""

    def __init__(self, path):
        doc = _run(["--arena", path])["arena"]
        self.path = path
        self.facade_x = float(doc["facade_x"])
        self.corners = {lid: np.asarray(lm["outer_corners"], dtype=float) for lid, lm in doc["landmarks"].items()}


class Camera:
    """imav::CameraModel and the base -> optical mount; project() asks the C++ model itself."""

    def __init__(self, info_path, mount_path):
        doc = _run(["--camera-info", info_path, "--camera-mount", mount_path])["camera"]
        self.info_path = info_path
        self.K = np.asarray(doc["K"], dtype=float)
        self.D = np.asarray(doc["D"], dtype=float)
        self.width, self.height = int(doc["width"]), int(doc["height"])
        # p_base = R_base_optical p_optical + t_base_optical.
        self.R_base_optical = np.asarray(doc["R_base_optical"], dtype=float)
        self.t_base_optical = np.asarray(doc["t_base_optical"], dtype=float)
        self._server = None

    def project(self, p_optical):
        """Raw pixels (N, 2) of optical-frame points (N, 3), and d pixel / d point (N, 2, 3); NaN
        for a point behind the camera."""
        points = np.asarray(p_optical, dtype=float).reshape(-1, 3)
        answer = self._ask(json.dumps(points.tolist()))
        nan_px, nan_J = [np.nan] * 2, [[np.nan] * 3] * 2
        px = np.array([p if p is not None else nan_px for p in answer["px"]], dtype=float).reshape(-1, 2)
        J = np.array([j if j is not None else nan_J for j in answer["J"]], dtype=float).reshape(-1, 2, 3)
        return px, J

    def _ask(self, line):
        if self._server is None or self._server.poll() is not None:
            try:
                self._server = subprocess.Popen([tool_path(), "--camera-info", self.info_path, "--project"],
                                                stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
            except OSError as e:
                raise InputError(f"cannot run {TOOL}: {e.strerror}")
        self._server.stdin.write(line + "\n")
        self._server.stdin.flush()
        reply = self._server.stdout.readline()
        if not reply:
            raise InputError(f"{TOOL} --project ended without an answer")
        return json.loads(reply)

    def close(self):
        if self._server is not None:
            self._server.stdin.close()
            self._server.wait()
            self._server = None

    def __del__(self):
        try:
            self.close()
        except (OSError, ValueError):
            pass
