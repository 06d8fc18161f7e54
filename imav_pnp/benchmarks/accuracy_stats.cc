#include "accuracy_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace imav::pnp {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

double Mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? std::nan("") : s / v.size();
}

}  // namespace

Trial Evaluate(const PnpResult& r, const SyntheticCase& c, double bound_position_var) {
  Trial t;
  t.ok = r.ok;
  t.time_us = r.time_us;
  t.bound_position_var = bound_position_var;
  if (!r.ok) return t;
  for (int k = 0; k < 3; ++k) {
    const double cosine = std::clamp(r.R.col(k).dot(c.R.col(k)), -1.0, 1.0);
    t.rotation_deg = std::max(t.rotation_deg, std::acos(cosine) * 180.0 / M_PI);
  }
  t.translation_pct = 100.0 * (r.t - c.t).norm() / c.t.norm();
  t.position_m = ((-r.R.transpose() * r.t) - (-c.R.transpose() * c.t)).norm();
  return t;
}

Summary Summarise(const std::vector<Trial>& trials) {
  Summary s;
  s.trials = static_cast<int>(trials.size());
  std::vector<double> rot, trans, pos, pos2, bound, time;
  for (const Trial& t : trials) {
    time.push_back(t.time_us);
    if (std::isfinite(t.bound_position_var)) bound.push_back(t.bound_position_var);
    if (!t.ok) {
      ++s.failures;
      continue;
    }
    if (t.position_m > 5.0 * std::sqrt(t.bound_position_var)) ++s.gross;
    rot.push_back(t.rotation_deg);
    trans.push_back(t.translation_pct);
    pos.push_back(t.position_m);
    pos2.push_back(t.position_m * t.position_m);
  }
  s.rotation_mean = Mean(rot);
  s.rotation_median = Median(rot);
  s.translation_mean = Mean(trans);
  s.translation_median = Median(trans);
  s.position_rms = std::sqrt(Mean(pos2));
  s.position_median = Median(pos);
  s.bound_rms = std::sqrt(Mean(bound));
  s.time_median_us = Median(time);
  return s;
}

std::string MarkdownHeader() {
  return "| setting | method | fail % | gross % | rot mean / median (deg) | trans mean / median (%) | "
         "pos RMS / median (m) | CRB pos RMS (m) | RMS / CRB | µs |\n"
         "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
}

std::string MarkdownRow(const std::string& setting, const std::string& method, const Summary& s) {
  char line[512];
  std::snprintf(line, sizeof(line),
                "| %s | %s | %.1f | %.1f | %.2f / %.2f | %.2f / %.2f | %.3f / %.3f | %.3f | %.2f | %.0f |\n",
                setting.c_str(), method.c_str(), 100.0 * s.failures / s.trials, 100.0 * s.gross / s.trials,
                s.rotation_mean, s.rotation_median, s.translation_mean, s.translation_median, s.position_rms,
                s.position_median, s.bound_rms, s.position_rms / s.bound_rms, s.time_median_us);
  return line;
}

}  // namespace imav::pnp
