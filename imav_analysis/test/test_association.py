"""Association with ground truth by stamp: exact, interpolated, nearest, unmatched."""
import math

import numpy as np
import pytest

from imav_analysis import rotations
from imav_analysis.trajectory import Trajectory, associate, tum_lines

MS = 1_000_000


def yaw_q(yaw):
    return [0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)]


@pytest.fixture
def reference():
    # Samples at 0, 10, 20 and 50 ms: a gap wider than the tolerance between the last two.
    t = np.array([0, 10, 20, 50]) * MS
    p = np.array([[0.0, 0, 0], [1.0, 2, 3], [2.0, 4, 6], [5.0, 10, 15]])
    q = np.array([yaw_q(0.0), yaw_q(0.1), yaw_q(0.2), yaw_q(0.5)])
    return Trajectory("gt", t, p, q)


def test_exact_interpolated_nearest_and_unmatched(reference):
    stamps = np.array([10, 14, 23, 31, 35, 47, -11, 61]) * MS
    matched, p, q = associate(reference, stamps, 0.01)
    assert matched.tolist() == [True, True, True, False, False, True, False, False]
    assert p[0] == pytest.approx([1, 2, 3], abs=1e-12)          # exact
    assert p[1] == pytest.approx([1.4, 2.8, 4.2], abs=1e-12)    # between 10 and 20 ms, both within 10 ms
    assert p[2] == pytest.approx([2, 4, 6], abs=1e-12)          # only 20 ms is near: nearest
    assert p[3] == pytest.approx([5, 10, 15], abs=1e-12)        # only 50 ms is near
    assert rotations.angle_between(q[1], yaw_q(0.14)) == pytest.approx(0.0, abs=1e-12)  # slerp


def test_tolerance_is_inclusive(reference):
    matched, _, _ = associate(reference, np.array([30, 40]) * MS, 0.01)
    assert matched.tolist() == [True, True]


def test_duplicate_stamps_keep_the_last_and_order_by_stamp():
    t = Trajectory("x", [20, 10, 10], [[2, 0, 0], [1, 0, 0], [1.5, 0, 0]], [yaw_q(0)] * 3, [25, 11, 12])
    assert t.stamps_ns.tolist() == [10, 20] and t.duplicates == 1
    assert t.positions[:, 0].tolist() == [1.5, 2.0]
    assert t.latencies() * 1e9 == pytest.approx([2, 5])


def test_slerp_takes_the_short_arc_and_angles_are_exact_near_zero():
    a, b = np.array(yaw_q(0.2)), -np.array(yaw_q(0.4))  # the same rotation as yaw 0.4, other sign
    assert rotations.angle_between(rotations.slerp(a, b, 0.5), yaw_q(0.3)) == pytest.approx(0.0, abs=1e-12)
    assert rotations.angle_between(yaw_q(0.0), yaw_q(1e-9)) == pytest.approx(1e-9, rel=1e-6)


def test_tum_line_format():
    t = Trajectory("x", [1_500_000_001], [[1.0, -2.0, 3.25]], [[0.0, 0.0, 0.0, 1.0]])
    assert tum_lines(t) == ["1.500000001 1.000000000 -2.000000000 3.250000000 0.000000000 0.000000000 "
                            "0.000000000 1.000000000"]
