#include "imav_pnp/json_case.h"

#include <cmath>

namespace imav::pnp {
namespace {

using nlohmann::json;

// A list of exactly `count` finite numbers (count 0: any length), else an error naming the key.
bool Numbers(const json& v, const std::string& key, size_t count, std::vector<double>* out, std::string* error) {
  if (!v.is_array() || (count > 0 && v.size() != count)) {
    *error = "'" + key + "' must be a list of " + (count > 0 ? std::to_string(count) + " " : "") + "numbers";
    return false;
  }
  out->clear();
  for (const auto& x : v) {
    if (!x.is_number()) {
      *error = "'" + key + "' must hold numbers only";
      return false;
    }
    const double d = x.get<double>();
    if (!std::isfinite(d)) {
      *error = "'" + key + "' holds a non-finite number";
      return false;
    }
    out->push_back(d);
  }
  return true;
}

template <int D>
bool Points(const json& root, const std::string& key, std::vector<Eigen::Matrix<double, D, 1>>* out,
            std::string* error) {
  if (!root.contains(key)) {
    *error = "missing key '" + key + "'";
    return false;
  }
  const json& v = root[key];
  if (!v.is_array()) {
    *error = "'" + key + "' must be a list of points";
    return false;
  }
  out->clear();
  std::vector<double> xs;
  for (size_t j = 0; j < v.size(); ++j) {
    if (!Numbers(v[j], key + "[" + std::to_string(j) + "]", D, &xs, error)) return false;
    out->push_back(Eigen::Map<const Eigen::Matrix<double, D, 1>>(xs.data()));
  }
  return true;
}

}  // namespace

bool ParseCase(const std::string& line, PnpProblem* problem, json* id, std::string* error) {
  *id = nullptr;
  json root = json::parse(line, nullptr, false);  // NaN and Infinity are not JSON: they fail here
  if (root.is_discarded()) {
    *error = "not valid JSON";
    return false;
  }
  if (!root.is_object()) {
    *error = "a case must be a JSON object";
    return false;
  }
  if (root.contains("id")) *id = root["id"];
  *problem = PnpProblem();
  std::vector<double> xs;
  if (!root.contains("K")) {
    *error = "missing key 'K'";
    return false;
  }
  if (!Numbers(root["K"], "K", 9, &xs, error)) return false;
  problem->K = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(xs.data());
  if (root.contains("dist") && !root["dist"].is_null()) {
    if (!Numbers(root["dist"], "dist", 0, &xs, error)) return false;
    if (xs.size() > 5) {
      *error = "'dist' must hold at most 5 coefficients (k1, k2, p1, p2, k3)";
      return false;
    }
    for (size_t k = 0; k < xs.size(); ++k) problem->dist[k] = xs[k];
  }
  if (!Points<3>(root, "object_points", &problem->object_points, error)) return false;
  if (!Points<2>(root, "image_points", &problem->image_points, error)) return false;
  if (root.contains("sigma_px") && !root["sigma_px"].is_null()) {
    const json& s = root["sigma_px"];
    if (!s.is_number() || !std::isfinite(s.get<double>()) || !(s.get<double>() > 0.0)) {
      *error = "'sigma_px' must be a positive number";
      return false;
    }
    problem->sigma_px.assign(problem->object_points.size(), s.get<double>());
  }
  return true;
}

nlohmann::ordered_json ResultToJson(const json& id, const PnpResult& r) {
  if (!r.ok) return ErrorToJson(id, r.status);
  nlohmann::ordered_json out;
  out["id"] = id;
  out["ok"] = true;
  std::vector<double> R, cov;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R.push_back(r.R(i, j));
  }
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) cov.push_back(r.covariance(i, j));
  }
  out["R"] = R;
  out["t"] = {r.t.x(), r.t.y(), r.t.z()};
  out["reproj_rms_px"] = r.reproj_rms_px;
  out["time_us"] = r.time_us;
  out["cov"] = cov;
  return out;
}

nlohmann::ordered_json ErrorToJson(const json& id, const std::string& error) {
  nlohmann::ordered_json out;
  out["id"] = id;
  out["ok"] = false;
  out["error"] = error;
  return out;
}

std::string SolveLine(Method method, const std::string& line, const PnpOptions& options) {
  PnpProblem problem;
  json id;
  std::string error;
  if (!ParseCase(line, &problem, &id, &error)) return ErrorToJson(id, error).dump();
  return ResultToJson(id, SolvePnp(method, problem, options)).dump();
}

}  // namespace imav::pnp
