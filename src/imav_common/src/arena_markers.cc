#include "imav_common/arena_markers.h"

namespace imav {
namespace {

std_msgs::ColorRGBA Rgba(const Eigen::Vector3d& c, double alpha) {
  std_msgs::ColorRGBA out;
  out.r = c.x();
  out.g = c.y();
  out.b = c.z();
  out.a = alpha;
  return out;
}

visualization_msgs::Marker Cube(const Arena& arena, const std::string& ns, int id, const Eigen::Vector3d& min,
                                const Eigen::Vector3d& max, const Eigen::Vector3d& colour, double alpha) {
  visualization_msgs::Marker m;
  m.header.frame_id = arena.world_frame;
  m.ns = ns;
  m.id = id;
  m.type = visualization_msgs::Marker::CUBE;
  m.action = visualization_msgs::Marker::ADD;
  const Eigen::Vector3d centre = (min + max) / 2, size = max - min;
  m.pose.position.x = centre.x();
  m.pose.position.y = centre.y();
  m.pose.position.z = centre.z();
  m.pose.orientation.w = 1.0;
  m.scale.x = size.x();
  m.scale.y = size.y();
  m.scale.z = size.z();
  m.color = Rgba(colour, alpha);
  return m;
}

}  // namespace

visualization_msgs::MarkerArray ArenaMarkers(const Arena& arena) {
  visualization_msgs::MarkerArray out;
  int id = 0;
  for (const Box& b : arena.solids) {
    out.markers.push_back(Cube(arena, "walls", id++, b.min, b.max, arena.wall_colour, 0.6));
  }
  const double x = arena.FacadeX();
  for (const Landmark* lm : arena.Landmarks()) {
    for (const FacadeRect& r : lm->bars) {
      // Painted bars: drawn a centimetre proud of the wall so they show in rviz.
      out.markers.push_back(Cube(arena, lm->id, id++, {x - 0.01, r.y0, r.z0}, {x, r.y1, r.z1}, lm->colour, 1.0));
    }
  }
  const Eigen::Vector3d& lz = arena.landing_zone_centre;
  const double r = arena.landing_zone_radius;
  out.markers.push_back(Cube(arena, "landing_zone", id++, lz - Eigen::Vector3d(r, r, 0.0),
                             lz + Eigen::Vector3d(r, r, 0.01), {0.1, 0.8, 0.1}, 0.5));
  const Eigen::Vector3d& to = arena.points.at("takeoff");
  out.markers.push_back(Cube(arena, "takeoff", id++, to - Eigen::Vector3d(0.3, 0.3, 0.0),
                             to + Eigen::Vector3d(0.3, 0.3, 0.01), {0.9, 0.9, 0.1}, 0.5));
  return out;
}

}  // namespace imav
