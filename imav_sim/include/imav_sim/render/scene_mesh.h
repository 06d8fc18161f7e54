// The arena as triangles for the renderer: per vertex a world position, the face's outward normal
// and the surface's albedo (linear RGB), counter-clockwise seen from the side the normal points to.
#pragma once

#include <array>
#include <vector>

#include "imav_common/arena.h"
#include "imav_sim/renderer.h"

namespace imav::sim {

struct MeshVertex {
  float position[3];
  float normal[3];
  float albedo[3];
};

using Mesh = std::vector<MeshVertex>;  // a triangle list

// Ground (cut around the house, whose floor has the interior colour) and the visible surface of the
// house's solids, in an order that draws it right from any viewpoint above the ground without a
// depth test (back faces culled): the ground outside the house, then the interior (the floor, the
// cavity's faces, the reveals of the openings), then the hull's faces. Hull faces have the wall
// colour, the others the interior colour. From outside the house the interior shows only through
// the façade's openings, so a renderer may clip it to them. The surface is watertight: where
// pieces meet, each one's edge carries the other's corners (no T-junctions).
struct StaticScene {
  Mesh vertices;
  // The ground outside the house, vertices [0, interior_begin), cell by cell in order.
  struct GroundCell {
    Eigen::Vector2d lo, hi;  // its extent on z = 0
    size_t begin, end;       // its vertices
  };
  std::vector<GroundCell> ground;
  size_t interior_begin = 0, interior_end = 0;  // the interior's vertices
};
StaticScene StaticSceneMesh(const Arena& arena);

// A painted frame (the door's or the window's) for the anti-aliased pass: its pixels' coverage is
// computed exactly from two rectangles on the façade plane, coverage(outer) - coverage(opening),
// so its edges are subpixel-accurate without multisampling. Rectangles are (y0, y1, z0, z1).
struct FrameVertex {
  float position[3];
  float albedo[3];
  float outer[4];    // the frame's outer extent
  float opening[4];  // the opening it surrounds (outer minus opening is the union of its bars)
};

// Every frame as a ring of non-overlapping quads on the façade plane (facing -x) covering its bars
// grown by margins[i] metres outwards and into the opening (i in Arena::Landmarks() order), so
// that every pixel the frame touches gets exactly one fragment. Margins are clamped to leave the
// ring's inner quads inside the opening.
std::vector<FrameVertex> FrameRingMesh(const Arena& arena, const std::array<double, 2>& margins);

// Closed axis-aligned boxes, one albedo each.
Mesh DistractorMesh(const std::vector<Distractor>& distractors);

}  // namespace imav::sim
