#include "imagery_eval.h"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace imav::detector::test {

using imagery::FrameTruth;
using imagery::ViewKind;

CameraModel DetectorCamera(const imagery::CameraSpec& spec) {
  CameraModel c;
  c.name = "imagery";
  c.width = spec.width, c.height = spec.height;
  c.K << spec.fx, 0, spec.cx, 0, spec.fy, spec.cy, 0, 0, 1;
  c.D = spec.dist;
  return c;
}

ImageRecord Grade(const imagery::GeneratedImage& image, const std::vector<FrameDetection>& detections, double time_ms) {
  ImageRecord r;
  r.conditions = image.conditions;
  r.truth = image.frames;
  r.detections = detections;
  r.time_ms = time_ms;
  const bool negative = image.conditions.kind == ViewKind::kNegative;
  auto truth_of = [&](const std::string& id) -> const FrameTruth* {
    for (const auto& t : image.frames) {
      if (t.id == id) return &t;
    }
    return nullptr;
  };
  for (const FrameDetection& d : detections) {
    const FrameTruth* t = truth_of(d.id);
    if (negative || !t || (!t->fully_visible && !t->partly_visible)) {
      ++r.false_detections;
      r.errors.push_back("false detection: " + d.id);
      continue;
    }
    for (int k = 0; k < 4; ++k) {
      if (!d.corner_valid[k]) continue;
      // Identity: the nearest of every true corner, outer and inner, of both frames, must be this one.
      double best = 1e300;
      std::string best_id;
      int best_k = -1;
      bool best_outer = false;
      for (const auto& f : image.frames) {
        for (int j = 0; j < 4; ++j) {
          for (const bool outer : {true, false}) {
            const Eigen::Vector2d& p = outer ? f.outer[j] : f.inner[j];
            if (!p.allFinite()) continue;
            const double e = (d.corners_raw[k] - p).norm();
            if (e < best) best = e, best_id = f.id, best_k = j, best_outer = outer;
          }
        }
      }
      CornerRecord c;
      c.frame = d.id;
      c.corner = k;
      c.ex = d.corners_raw[k].x() - t->outer[k].x();
      c.ey = d.corners_raw[k].y() - t->outer[k].y();
      c.sigma = d.sigma_px[k];
      c.distance_m = t->distance_m;
      c.frame_fully_visible = t->fully_visible;
      c.identity_ok = best_id == d.id && best_k == k && best_outer;
      if (!c.identity_ok) {
        ++r.identity_errors;
        std::ostringstream m;
        m << "identity error: " << d.id << " corner " << k << " at (" << d.corners_raw[k].x() << ", " << d.corners_raw[k].y()
          << ") is nearest " << best_id << (best_outer ? " outer " : " inner ") << best_k;
        r.errors.push_back(m.str());
      }
      r.corners.push_back(c);
    }
  }
  for (const FrameTruth& t : image.frames) {
    if (negative) break;
    FrameOutcome o;
    o.id = t.id;
    o.wanted = t.fully_visible && t.height_px >= 30.0;
    for (int k = 0; k < 4; ++k) o.visible_corners += t.corner_visible[k];
    for (const FrameDetection& d : detections) {
      if (d.id != t.id) continue;
      for (int k = 0; k < 4; ++k) o.valid_corners += d.corner_valid[k];
      o.reported = o.valid_corners > 0;
      bool all_ok = o.valid_corners == 4;
      for (const CornerRecord& c : r.corners) {
        if (c.frame == t.id && !c.identity_ok) all_ok = false;
      }
      o.found = all_ok;
    }
    if (o.wanted && !o.found) {
      std::ostringstream m;
      m << "missed " << t.id << " (" << std::fixed << std::setprecision(1) << t.height_px << " px tall, " << t.distance_m
        << " m, " << o.valid_corners << " valid corners)";
      r.errors.push_back(m.str());
    }
    r.frames.push_back(o);
  }
  return r;
}

void Stats::Add(const ImageRecord& r) {
  ++images;
  const bool negative = r.conditions.kind == ViewKind::kNegative;
  if (negative) ++negatives, negative_detections += static_cast<int>(r.detections.size());
  false_detections += r.false_detections;
  identity_errors += r.identity_errors;
  for (const FrameOutcome& o : r.frames) {
    wanted += o.wanted;
    found += o.wanted && o.found;
  }
  for (size_t i = 0; i < r.truth.size() && !negative; ++i) {
    const FrameTruth& t = r.truth[i];
    if (!t.partly_visible) continue;
    ++partial_frames;
    partial_visible_corners += r.frames[i].visible_corners;
    partial_reported += r.frames[i].reported;
    partial_valid_corners += r.frames[i].valid_corners;
  }
  for (const CornerRecord& c : r.corners) {
    if (!c.identity_ok) continue;
    if (c.frame_fully_visible) sum_sq += c.ex * c.ex + c.ey * c.ey, ++corners;
    if (c.sigma > 0) {
      sum_ratio_u += (c.ex / c.sigma) * (c.ex / c.sigma);
      sum_ratio_v += (c.ey / c.sigma) * (c.ey / c.sigma);
      ++ratio_n;
    }
  }
  sum_time_ms += r.time_ms;
  max_time_ms = std::max(max_time_ms, r.time_ms);
}

Stats Summarise(const std::vector<ImageRecord>& records, const std::function<bool(const ImageRecord&)>& keep) {
  Stats s;
  for (const auto& r : records) {
    if (!keep || keep(r)) s.Add(r);
  }
  return s;
}

namespace {

using Pred = std::function<bool(const ImageRecord&)>;

Grouping Bins(const std::string& unit, const std::vector<double>& edges, std::function<double(const ImageRecord&)> value) {
  Grouping g;
  for (size_t i = 0; i + 1 < edges.size(); ++i) {
    std::ostringstream label;
    label << edges[i] << "-" << edges[i + 1] << unit;
    const double lo = edges[i], hi = edges[i + 1];
    const bool last = i + 2 == edges.size();
    g.emplace_back(label.str(), [=](const ImageRecord& r) {
      const double v = value(r);
      return v >= lo && (v < hi || (last && v <= hi + 1e-9));
    });
  }
  return g;
}

double NearestFrameDistance(const ImageRecord& r) {
  double d = 1e300;
  for (const auto& t : r.truth) {
    if (t.fully_visible || t.partly_visible) d = std::min(d, t.distance_m);
  }
  return d > 1e299 ? r.conditions.facade_distance_m : d;
}

}  // namespace

std::map<std::string, Grouping> ConditionGroups() {
  using imagery::CameraEffects;
  std::map<std::string, Grouping> g;
  g["kind"] = {{"full", [](const ImageRecord& r) { return r.conditions.kind == ViewKind::kFull; }},
               {"partial", [](const ImageRecord& r) { return r.conditions.kind == ViewKind::kPartial; }},
               {"negative", [](const ImageRecord& r) { return r.conditions.kind == ViewKind::kNegative; }}};
  g["compression"] = {
      {"none", [](const ImageRecord& r) { return r.conditions.effects.compression == CameraEffects::Compression::kNone; }},
      {"JPEG 40-59", [](const ImageRecord& r) {
         return r.conditions.effects.compression == CameraEffects::Compression::kJpeg && r.conditions.effects.jpeg_quality < 60;
       }},
      {"JPEG 60-79", [](const ImageRecord& r) {
         const auto& e = r.conditions.effects;
         return e.compression == CameraEffects::Compression::kJpeg && e.jpeg_quality >= 60 && e.jpeg_quality < 80;
       }},
      {"JPEG 80-95", [](const ImageRecord& r) {
         return r.conditions.effects.compression == CameraEffects::Compression::kJpeg && r.conditions.effects.jpeg_quality >= 80;
       }},
      {"H.264", [](const ImageRecord& r) { return r.conditions.effects.compression == CameraEffects::Compression::kH264; }}};
  g["distance to the nearest frame"] = Bins(" m", {0, 3, 5, 8, 12, 17}, NearestFrameDistance);
  g["defocus blur sigma"] = Bins(" px", {0, 0.5, 1.0, 1.5}, [](const ImageRecord& r) { return r.conditions.effects.optical_blur_sigma_px; });
  g["motion blur"] = Bins(" px", {0, 0.01, 3, 6}, [](const ImageRecord& r) { return r.conditions.effects.motion_blur_px; });
  g["noise sigma"] = Bins(" grey levels", {0, 3, 6, 8}, [](const ImageRecord& r) { return r.conditions.effects.noise_sigma; });
  g["brightness"] = Bins("", {0.5, 0.8, 1.1, 1.4}, [](const ImageRecord& r) { return r.conditions.brightness; });
  g["white balance (largest deviation)"] = Bins("", {0.0, 0.05, 0.1, 0.2}, [](const ImageRecord& r) {
    return std::max(std::abs(r.conditions.effects.wb_red - 1.0), std::abs(r.conditions.effects.wb_blue - 1.0));
  });
  g["vignetting"] = Bins("", {0, 0.15, 0.3, 0.45}, [](const ImageRecord& r) { return r.conditions.effects.vignetting; });
  g["|roll|"] = Bins(" deg", {0, 10, 20, 30}, [](const ImageRecord& r) { return std::abs(r.conditions.roll_deg); });
  g["|azimuth|"] = Bins(" deg", {0, 10, 20, 30}, [](const ImageRecord& r) { return std::abs(r.conditions.azimuth_deg); });
  g["Bayer"] = {{"no", [](const ImageRecord& r) { return !r.conditions.effects.bayer; }},
                {"yes", [](const ImageRecord& r) { return r.conditions.effects.bayer; }}};
  g["light"] = {{"indoor", [](const ImageRecord& r) { return !r.conditions.outdoor; }},
                {"outdoor, no shadow", [](const ImageRecord& r) { return r.conditions.outdoor && !r.conditions.facade_shadow; }},
                {"outdoor, façade shadow", [](const ImageRecord& r) { return r.conditions.facade_shadow; }}};
  g["red paint saturation"] = Bins("", {0.6, 0.75, 0.9, 1.0}, [](const ImageRecord& r) { return r.conditions.red_hsv[1]; });
  g["blue paint saturation"] = Bins("", {0.5, 0.7, 0.85, 1.0}, [](const ImageRecord& r) { return r.conditions.blue_hsv[1]; });
  g["red paint value"] = Bins("", {0.35, 0.55, 0.75, 0.95}, [](const ImageRecord& r) { return r.conditions.red_hsv[2]; });
  g["blue paint value"] = Bins("", {0.3, 0.5, 0.7, 0.95}, [](const ImageRecord& r) { return r.conditions.blue_hsv[2]; });
  Grouping walls;
  for (const char* w : {"plaster", "boards", "bricks", "panels", "corrugated"}) {
    walls.emplace_back(w, [w = std::string(w)](const ImageRecord& r) { return r.conditions.wall_texture == w; });
  }
  g["wall"] = walls;
  g["distractors"] = {{"none", [](const ImageRecord& r) { return r.conditions.distractors.empty(); }},
                      {"some", [](const ImageRecord& r) { return !r.conditions.distractors.empty(); }},
                      {"a car", [](const ImageRecord& r) {
                         for (const auto& d : r.conditions.distractors) {
                           if (d.find("car") != std::string::npos) return true;
                         }
                         return false;
                       }}};
  g["occluders"] = {{"none", [](const ImageRecord& r) { return r.conditions.occluders.empty(); }},
                    {"some", [](const ImageRecord& r) { return !r.conditions.occluders.empty(); }}};
  return g;
}

std::vector<std::pair<std::string, std::function<bool(double)>>> DistanceBins() {
  const double edges[] = {1.5, 3, 5, 8, 12, 17};
  std::vector<std::pair<std::string, std::function<bool(double)>>> out;
  for (int i = 0; i < 5; ++i) {
    std::ostringstream label;
    label << (i == 0 ? 0.0 : edges[i]) << "-" << edges[i + 1] << " m";
    const double lo = i == 0 ? 0.0 : edges[i], hi = edges[i + 1];
    out.emplace_back(label.str(), [=](double d) { return d >= lo && d < hi; });
  }
  return out;
}

std::vector<RatioBin> RatiosByDistance(const std::vector<ImageRecord>& records) {
  std::vector<RatioBin> out;
  for (const auto& [label, in] : DistanceBins()) {
    RatioBin b;
    b.label = label;
    double su = 0, sv = 0;
    for (const auto& r : records) {
      for (const CornerRecord& c : r.corners) {
        if (!c.identity_ok || !(c.sigma > 0) || !in(c.distance_m)) continue;
        su += (c.ex / c.sigma) * (c.ex / c.sigma), sv += (c.ey / c.sigma) * (c.ey / c.sigma), ++b.n;
      }
    }
    b.rms_u = b.n ? std::sqrt(su / b.n) : 0, b.rms_v = b.n ? std::sqrt(sv / b.n) : 0;
    out.push_back(b);
  }
  return out;
}

std::string MarkdownTable(const std::vector<ImageRecord>& records, const Grouping& rows) {
  std::ostringstream o;
  o << "| condition | images | recall (found / wanted) | corner RMS px (n) | error/sigma u, v | partial: reported / frames, valid / visible corners | identity errors | false detections |\n";
  o << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  o << std::fixed;
  for (const auto& [label, keep] : rows) {
    const Stats s = Summarise(records, keep);
    if (s.images == 0) continue;
    o << "| " << label << " | " << s.images << " | ";
    if (s.wanted) {
      o << std::setprecision(1) << 100.0 * s.Recall() << " % (" << s.found << "/" << s.wanted << ")";
    } else {
      o << "-";
    }
    o << " | ";
    if (s.corners) o << std::setprecision(3) << s.RmsPx() << " (" << s.corners << ")";
    else o << "-";
    o << " | ";
    if (s.ratio_n) o << std::setprecision(2) << s.RatioU() << ", " << s.RatioV();
    else o << "-";
    o << " | ";
    if (s.partial_frames) {
      o << s.partial_reported << "/" << s.partial_frames << ", " << s.partial_valid_corners << "/" << s.partial_visible_corners;
    } else {
      o << "-";
    }
    o << " | " << s.identity_errors << " | " << s.false_detections << " |\n";
  }
  return o.str();
}

}  // namespace imav::detector::test
