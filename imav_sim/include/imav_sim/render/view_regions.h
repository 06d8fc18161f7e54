// Regions of the view the painter's order can leave out or fill as blocks, for it paints the
// ground first and everything else over it:
// - the ground cells the house hides wherever the view can show them (near the façade, half a
//   frame's fill) can be left out;
// - the rows whose every ray meets the ground (up to half of every frame) can be filled with its
//   colour as a block instead of having it rasterised (the house, which may stand in front of it,
//   is drawn over them);
// - the rows that see nothing but the façade's wall outside the frames' boxes (all of the view
//   near it) can be filled with the wall's colour and nothing drawn in them but in the boxes.
// Either way the image stays the same to the bit.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <vector>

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

// The pinhole view's rows, as GL window rows (0 at the bottom), whose every pixel's ray meets the
// ground plane z = 0 inside the rectangle [lo, hi] (1 cm smaller) at least 2 `near` ahead of the
// camera (whatever stands in front): [first, last), empty when first == last. A row of margin is
// left out at each end.
struct RowSpan {
  int first = 0, last = 0;
};
RowSpan GroundRows(const PinholeView& view, const Eigen::Isometry3d& optical_in_world, double near,
                   const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);

// GL window pixels [x0, x1) x [y0, y1), rows from the bottom; empty when x1 <= x0 or y1 <= y0.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// The rows of the view (as GroundRows) whose every pixel looks at the façade's wall plane from in
// front of it, inside the house's façade rectangle (1 cm smaller) and at least 2 `near` ahead. The
// frames and openings on it lie inside FrameBoxes.
RowSpan FacadeRows(const Arena& arena, const PinholeView& view, const Eigen::Isometry3d& optical_in_world, double near);

// Per frame in view (the door's and the window's, their openings inside; margins in
// Arena::Landmarks() order): the box of GL window pixels the frame grown by margins[i] metres can
// colour, with two to spare, clipped to the view; boxes that overlap are merged, in no set order. nullopt when a frame reaches behind the
// camera, where its image is unbounded.
std::optional<std::vector<PixelRect>> FrameBoxes(const Arena& arena, const PinholeView& view,
                                                 const Eigen::Isometry3d& optical_in_world, double near,
                                                 const std::array<double, 2>& margins);

}  // namespace imav::sim
