// The IMAV 2016 arena (config/arena.yaml) as every consumer sees it.
//
// World frame: ENU, metres, origin at the take-off point on the floor. The house is an axis-aligned
// box whose façade is its wall at min.x, facing -x; door and window are openings in that wall with a
// coloured frame painted on the façade around them.
#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace imav {

// A bad arena file: the message names the key and what is wrong with it.
class ArenaError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Box {
  std::string name;
  Eigen::Vector3d min;
  Eigen::Vector3d max;
};

// A rectangle on the façade plane (x = facade_x), spanning y in [y0, y1] and z in [z0, z1].
struct FacadeRect {
  double y0, y1, z0, z1;
};

// Corner order used everywhere: top-left, top-right, bottom-right, bottom-left as seen from
// outside the house (looking along +x, so "left" is +y).
enum Corner { kTopLeft = 0, kTopRight = 1, kBottomRight = 2, kBottomLeft = 3 };

struct Landmark {
  std::string id;  // "door" or "window"
  FacadeRect opening;  // the clear opening
  double frame_bar = 0.0;
  std::vector<std::string> frame_sides;  // of "left", "top", "right", "bottom"
  std::vector<FacadeRect> bars;          // the painted frame, one rectangle a side
  std::array<Eigen::Vector3d, 4> outer_corners;  // world, in Corner order
  Eigen::Vector3d colour;                        // linear RGB in [0, 1]

  // Centre of the opening, in world.
  Eigen::Vector3d OpeningCentre(double facade_x) const;
};

struct Arena {
  std::string world_frame;
  Eigen::Vector2d ground_size, ground_centre;
  Eigen::Vector3d ground_colour, sky_colour;

  Box house;  // outer extent
  double wall_thickness = 0.0;
  Eigen::Vector3d wall_colour, interior_colour;

  Landmark door, window;
  std::vector<Box> solids;  // walls (with the openings cut out) and roof: what a drone can hit

  std::map<std::string, Eigen::Vector3d> points;  // named points, e.g. "takeoff"
  Eigen::Vector3d landing_zone_centre;
  double landing_zone_radius = 0.0;

  double FacadeX() const { return house.min.x(); }
  const Landmark& LandmarkById(const std::string& id) const;  // throws ArenaError if unknown
  std::array<const Landmark*, 2> Landmarks() const { return {&door, &window}; }
  // Outward normal of the façade (towards the take-off side).
  static Eigen::Vector3d FacadeNormal() { return -Eigen::Vector3d::UnitX(); }
};

Arena ParseArena(const std::string& yaml_text);  // throws ArenaError
Arena LoadArena(const std::string& path);         // throws ArenaError

}  // namespace imav
