// pnp_solve's JSON Lines format, one case a line (see the issue and README):
//   in:  {"id": any, "K": [9 numbers, row-major], "dist": [k1,k2,p1,p2,k3] (optional),
//         "object_points": [[X,Y,Z],...], "image_points": [[u,v],...], "sigma_px": number (optional)}
//   out: {"id": same, "ok": true, "R": [9, row-major], "t": [3], "reproj_rms_px": x, "time_us": x,
//         "cov": [36, row-major, rotation vector then translation]}
//     or {"id": same, "ok": false, "error": "..."}
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "imav_pnp/pnp.h"

namespace imav::pnp {

// Parses one line. On failure returns false, sets *error, and *id to the case's id when it could
// be read (null otherwise).
bool ParseCase(const std::string& line, PnpProblem* problem, nlohmann::json* id, std::string* error);

// Keys in the order above.
nlohmann::ordered_json ResultToJson(const nlohmann::json& id, const PnpResult& result);
nlohmann::ordered_json ErrorToJson(const nlohmann::json& id, const std::string& error);

// One input line to one output line (no newline), for any line.
std::string SolveLine(Method method, const std::string& line, const PnpOptions& options = {});

}  // namespace imav::pnp
