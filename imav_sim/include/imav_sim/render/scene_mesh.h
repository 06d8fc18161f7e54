// The arena as triangles for the renderer: per vertex a world position, the face's outward normal
// and the surface's albedo (linear RGB), counter-clockwise seen from the side the normal points to.
#pragma once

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

// Ground (cut around the house, whose floor has the interior colour) and every solid of the house.
// Faces towards the outside have the wall colour, faces inside the house's extent (the interior and
// the reveals of the openings) the interior colour; faces covered by another solid are left out.
Mesh StaticSceneMesh(const Arena& arena);

// The door's and window's frame bars, exactly on the façade plane facing -x: the renderer draws
// them over the wall with a depth offset, so the painted edges sit where the arena says.
Mesh FrameBarsMesh(const Arena& arena);

// Closed axis-aligned boxes, one albedo each.
Mesh DistractorMesh(const std::vector<Distractor>& distractors);

}  // namespace imav::sim
