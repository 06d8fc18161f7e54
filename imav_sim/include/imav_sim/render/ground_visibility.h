// What the view sees of the ground, for the painter's order, which paints the ground first and
// everything else over it:
// - the cells the house hides wherever the view can show them (near the façade, half a frame's
//   fill) can be left out;
// - the rows that see nothing but the ground plane (up to half of every frame) can be filled with
//   its colour as a block instead of being rasterised.
// Either way the image stays the same to the bit.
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

// The pinhole view's rows, as GL window rows (0 at the bottom), whose every pixel looks at the
// ground plane z = 0 inside the rectangle [lo, hi] (1 cm smaller) at least 2 `near` ahead of the
// camera: [first, last), empty when first == last. A row of margin is left out where the span ends
// inside the view.
struct RowSpan {
  int first = 0, last = 0;
};
RowSpan GroundRows(const PinholeView& view, const Eigen::Isometry3d& optical_in_world, double near,
                   const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);

}  // namespace imav::sim
