// imav_imagery: writes seeded test images and their ground truth.
//   imav_imagery --kind full|partial|negative --seeds A-B --out DIR [--arena F] [--camera F]
//                [--size WxH] [--jpeg-quality Q] [--uncompressed] [--clean] [--format png|jpg]
// Each image is DIR/<kind>_<seed>.png (lossless: compression, when drawn, is already in its pixels);
// DIR/truth.jsonl gets one line per image (generator.h: TruthJson). Exit 2 on a usage error.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "imav_imagery/generator.h"

#ifndef IMAV_IMAGERY_CONFIG_DIR
#error "IMAV_IMAGERY_CONFIG_DIR must name the folder of arena.yaml and ardrone_front.yaml"
#endif

namespace {

int Usage(const std::string& why) {
  std::cerr << "imav_imagery: " << why << "\n"
            << "usage: imav_imagery --kind full|partial|negative --seeds A-B --out DIR [--arena F] [--camera F]\n"
            << "       [--size WxH] [--jpeg-quality Q] [--uncompressed] [--clean]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace imav::imagery;
  std::string kind_name, seeds, out_dir, size;
  std::string arena_path = std::string(IMAV_IMAGERY_CONFIG_DIR) + "/arena.yaml";
  std::string camera_path = std::string(IMAV_IMAGERY_CONFIG_DIR) + "/ardrone_front.yaml";
  Overrides o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "--kind") kind_name = next();
      else if (a == "--seeds") seeds = next();
      else if (a == "--out") out_dir = next();
      else if (a == "--arena") arena_path = next();
      else if (a == "--camera") camera_path = next();
      else if (a == "--size") size = next();
      else if (a == "--jpeg-quality") o.jpeg_quality = std::stoi(next());
      else if (a == "--uncompressed") o.uncompressed = true;
      else if (a == "--clean") o.clean = true;
      else return Usage("unknown argument " + a);
    } catch (const std::exception& e) {
      return Usage(e.what());
    }
  }
  ViewKind kind;
  if (!ParseViewKind(kind_name, &kind)) return Usage("--kind must be full, partial or negative");
  if (out_dir.empty()) return Usage("--out is required");
  unsigned long first = 0, last = 0;
  if (std::sscanf(seeds.c_str(), "%lu-%lu", &first, &last) != 2) {
    if (std::sscanf(seeds.c_str(), "%lu", &first) != 1) return Usage("--seeds must be A-B or A");
    last = first;
  }
  if (last < first) return Usage("--seeds: the range is empty");
  try {
    const ArenaSpec arena = ReadArenaYaml(arena_path);
    CameraSpec camera = ReadCameraYaml(camera_path);
    if (!size.empty()) {
      int w = 0, h = 0;
      if (std::sscanf(size.c_str(), "%dx%d", &w, &h) != 2) return Usage("--size must be WxH");
      camera = ScaleCamera(camera, w, h);
    }
    std::filesystem::create_directories(out_dir);
    const Generator gen(arena, camera);
    std::ofstream truth(out_dir + "/truth.jsonl", std::ios::app);
    for (unsigned long s = first; s <= last; ++s) {
      const GeneratedImage img = gen.Generate(kind, s, o);
      const std::string file = Name(kind) + "_" + std::to_string(s) + ".png";
      cv::Mat bgr;
      cv::cvtColor(img.rgb, bgr, cv::COLOR_RGB2BGR);
      if (!cv::imwrite(out_dir + "/" + file, bgr)) throw std::runtime_error("cannot write " + out_dir + "/" + file);
      truth << TruthJson(img, file) << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "imav_imagery: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
