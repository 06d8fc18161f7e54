#include "imav_sim/distractors.h"

namespace imav::sim {

std::vector<Distractor> DefaultDistractors(const Arena& arena) {
  const double fx = arena.FacadeX();
  const Eigen::Vector3d red = arena.door.colour, blue = arena.window.colour;
  std::vector<Distractor> d;
  // On the deck, between take-off and façade, off the entry axes.
  d.push_back({{fx - 5.0, 3.0, 0.0}, {fx - 4.6, 3.4, 0.4}, red});
  d.push_back({{fx - 3.5, -3.6, 0.0}, {fx - 3.1, -3.2, 0.8}, blue});
  // A sign on the façade, right of the window: red, solid (no opening), 2 cm proud of the wall.
  const double y1 = arena.house.min.y() + 0.9;
  d.push_back({{fx - 0.02, y1 - 0.5, 1.2}, {fx, y1, 1.6}, red});
  return d;
}

}  // namespace imav::sim
