// imav_arena_json: the arena, the camera and its mount as imav_common loads them, written as JSON,
// so that tools in other languages (imav_analysis) use the C++ loaders' results, checks included,
// instead of deriving them again.
//
//   imav_arena_json [--arena A.yaml] [--camera-info C.yaml --camera-mount M.yaml]
//     One JSON object on stdout, with the parts whose files are given:
//     {"arena": {"file", "world_frame", "facade_x",
//                "landmarks": {id: {"outer_corners": [[x, y, z] x 4]}}},   (Corner order, world)
//      "camera": {"file", "width", "height", "K": [[3] x 3], "D": [k1, k2, p1, p2, k3],
//                 "mount_file", "R_base_optical": [[3] x 3], "t_base_optical": [3]}}
//                 (p_base = R_base_optical p_optical + t_base_optical)
//   imav_arena_json --camera-info C.yaml --project
//     Serves CameraModel::ProjectWithJacobian line by line: each line of stdin a JSON list of
//     points in the optical frame, [[x, y, z], ...]; each line of stdout {"px": [[u, v], ...],
//     "J": [[[3], [3]], ...]} (d pixel / d point), null for a point behind the camera.
// Numbers are written with 17 significant digits: they read back to the same doubles.
// Exit status 2 on bad arguments or files, with the loader's message on stderr.
#include <nlohmann/json.hpp>

#include <iostream>
#include <map>
#include <string>

#include "imav_common/arena.h"
#include "imav_common/camera_model.h"

namespace imav {
namespace {

using nlohmann::json;

json Vector(const Eigen::VectorXd& v) {
  json out = json::array();
  for (int i = 0; i < v.size(); ++i) out.push_back(v(i));
  return out;
}

json Rows(const Eigen::MatrixXd& m) {
  json out = json::array();
  for (int r = 0; r < m.rows(); ++r) out.push_back(Vector(m.row(r).transpose()));
  return out;
}

json ArenaJson(const std::string& path) {
  const Arena arena = LoadArena(path);
  json landmarks = json::object();
  for (const Landmark* l : arena.Landmarks()) {
    json corners = json::array();
    for (const Eigen::Vector3d& c : l->outer_corners) corners.push_back(Vector(c));
    landmarks[l->id] = {{"outer_corners", corners}};
  }
  return {{"file", path}, {"world_frame", arena.world_frame}, {"facade_x", arena.FacadeX()}, {"landmarks", landmarks}};
}

json CameraJson(const std::string& info_path, const std::string& mount_path) {
  const CameraModel camera = LoadCameraInfoYaml(info_path);
  const Eigen::Isometry3d base_to_optical = LoadCameraMount(mount_path).BaseToOptical();
  json D = json::array();
  for (double d : camera.D) D.push_back(d);
  return {{"file", info_path},
          {"width", camera.width},
          {"height", camera.height},
          {"K", Rows(camera.K)},
          {"D", D},
          {"mount_file", mount_path},
          {"R_base_optical", Rows(base_to_optical.linear())},
          {"t_base_optical", Vector(base_to_optical.translation())}};
}

// One request line: a list of points; the answer: their pixels and Jacobians.
json Project(const CameraModel& camera, const json& points) {
  json px = json::array(), J = json::array();
  for (const json& p : points) {
    if (!p.is_array() || p.size() != 3) throw std::invalid_argument("each point must be [x, y, z]");
    const Eigen::Vector3d point(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    Eigen::Vector2d pixel;
    Eigen::Matrix<double, 2, 3> jacobian;
    if (camera.ProjectWithJacobian(point, &pixel, &jacobian)) {
      px.push_back(Vector(pixel));
      J.push_back(Rows(jacobian));
    } else {
      px.push_back(nullptr);
      J.push_back(nullptr);
    }
  }
  return {{"px", px}, {"J", J}};
}

int Serve(const CameraModel& camera) {
  std::string line;
  while (std::getline(std::cin, line)) {
    try {
      std::cout << Project(camera, json::parse(line)).dump() << std::endl;
    } catch (const std::exception& e) {  // a bad request: say so and end, as a bad file does
      std::cerr << "imav_arena_json: bad request: " << e.what() << "\n";
      return 2;
    }
  }
  return 0;
}

int Usage(const std::string& problem) {
  std::cerr << "imav_arena_json: " << problem
            << "\nusage: imav_arena_json [--arena A.yaml] [--camera-info C.yaml --camera-mount M.yaml]\n"
               "       imav_arena_json --camera-info C.yaml --project\n";
  return 2;
}

int Main(int argc, char** argv) {
  std::map<std::string, std::string> files;
  bool project = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--project") {
      project = true;
    } else if ((arg == "--arena" || arg == "--camera-info" || arg == "--camera-mount") && i + 1 < argc) {
      files[arg] = argv[++i];
    } else {
      return Usage("unknown or incomplete argument '" + arg + "'");
    }
  }
  try {
    if (project) {
      if (!files.count("--camera-info")) return Usage("--project needs --camera-info");
      return Serve(LoadCameraInfoYaml(files["--camera-info"]));
    }
    if (files.count("--camera-info") != files.count("--camera-mount")) {
      return Usage("--camera-info and --camera-mount go together");
    }
    if (files.empty()) return Usage("nothing to write");
    json out = json::object();
    if (files.count("--arena")) out["arena"] = ArenaJson(files["--arena"]);
    if (files.count("--camera-info")) out["camera"] = CameraJson(files["--camera-info"], files["--camera-mount"]);
    std::cout << out.dump(1) << "\n";
    return 0;
  } catch (const ArenaError& e) {
    std::cerr << "imav_arena_json: " << e.what() << "\n";
  } catch (const CameraError& e) {
    std::cerr << "imav_arena_json: " << e.what() << "\n";
  }
  return 2;
}

}  // namespace
}  // namespace imav

int main(int argc, char** argv) { return imav::Main(argc, argv); }
