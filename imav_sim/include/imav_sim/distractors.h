// Red and blue objects that are not frames, for the detector's negative cases: a red crate and a
// blue barrel-sized box on the deck in view of the take-off point, and a red sign on the façade.
#pragma once

#include <vector>

#include "imav_common/arena.h"
#include "imav_sim/renderer.h"

namespace imav::sim {

std::vector<Distractor> DefaultDistractors(const Arena& arena);

}  // namespace imav::sim
