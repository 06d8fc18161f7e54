// The arena as rviz markers: one cube per solid, one per frame bar, the landing zone and the
// take-off point. Message conversion only.
#pragma once

#include <visualization_msgs/MarkerArray.h>

#include "imav_common/arena.h"

namespace imav {
visualization_msgs::MarkerArray ArenaMarkers(const Arena& arena);
}
