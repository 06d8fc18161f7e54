// Per-trial errors of a PnP method against the truth and their summary as a Markdown row.
#pragma once

#include <string>
#include <vector>

#include "imav_pnp/pnp.h"
#include "imav_pnp/synthetic.h"

namespace imav::pnp {

struct Trial {
  bool ok = false;
  double rotation_deg = 0.0;     // Li's metric: the largest angle between matching columns of R
  double translation_pct = 0.0;  // |t - t_true| / |t_true|
  double position_m = 0.0;       // camera centre error
  double bound_position_var = 0.0;  // trace of the Cramér-Rao covariance of the camera centre
  double time_us = 0.0;
};

Trial Evaluate(const PnpResult& r, const SyntheticCase& c, double bound_position_var);

struct Summary {
  int trials = 0, failures = 0, gross = 0;  // gross: ok but the position error > 5 bound sigmas
  double rotation_mean = 0, rotation_median = 0, translation_mean = 0, translation_median = 0;
  double position_rms = 0, position_median = 0, bound_rms = 0, time_median_us = 0;
};

Summary Summarise(const std::vector<Trial>& trials);

std::string MarkdownHeader();
std::string MarkdownRow(const std::string& setting, const std::string& method, const Summary& s);

}  // namespace imav::pnp
