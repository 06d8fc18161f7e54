// Which pieces of the ground the house hides: the painter's order paints the ground first and the
// house over it, so near the façade most of the ground drawn would be painted over (half a frame's
// fill). A cell that is hidden wherever the view can show it can be left out, and the image stays
// the same to the bit.
#pragma once

#include <Eigen/Geometry>

#include "imav_common/arena.h"
#include "imav_sim/render/distortion_map.h"

namespace imav::sim {

// Whether every point of the ground rectangle [lo, hi] (on z = 0) that `view` can show, from
// `optical_in_world` with clipping at `near` metres, lies behind `hull` as seen from the camera. The
// hull is taken 1 cm smaller on every side, so that the rasteriser's rounding at its silhouette
// (far below a pixel) cannot uncover a left-out piece. Valid only with the camera outside the hull
// and for a hull drawn whole, its openings filled by what lies behind them.
bool GroundCellHidden(const Box& hull, const PinholeView& view, const Eigen::Isometry3d& optical_in_world, double near,
                      const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);

}  // namespace imav::sim
