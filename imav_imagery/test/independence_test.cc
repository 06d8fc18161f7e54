// The generator must share nothing with what it tests: the built libraries and tool link no OpenGL or
// OSMesa, no imav_sim and no imav_common (whose camera model the detector uses), load none of the
// stack's libraries, use none of their symbols, and their sources include none of their headers
// nor link them in CMake.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace {

std::string Shell(const std::string& command) {
  std::array<char, 4096> buf{};
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  if (!p) return "";
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  EXPECT_EQ(status, 0) << command;
  return out;
}

// The generator, its tool, and the H.264 round trip (which links imav_codec, the drone's video
// link: a codec, not the code under test).
const char* const kBinaries[] = {IMAGERY_LIBRARY, IMAGERY_TOOL, IMAGERY_H264_LIBRARY};

// What the library and the tool ask the loader for themselves (readelf's NEEDED): OpenCV, yaml-cpp
// and the C++ runtime, never a renderer or a library of the stack.
TEST(ImageryIndependence, LinksNoRendererAndNoStackLibrary) {
  const std::regex forbidden(R"((OSMesa|libGL|libOpenGL|libEGL|libgbm|imav_sim|imav_common|imav_detector|imav_pnp))",
                             std::regex::icase);
  for (const char* bin : kBinaries) {
    ASSERT_TRUE(std::filesystem::exists(bin)) << bin;
    const std::string needed = Shell(std::string("readelf -d '") + bin + "'");
    ASSERT_NE(needed.find("libopencv_core"), std::string::npos) << "readelf output looks wrong:\n" << needed;
    std::istringstream lines(needed);
    for (std::string line; std::getline(lines, line);) {
      if (line.find("NEEDED") == std::string::npos) continue;
      EXPECT_FALSE(std::regex_search(line, forbidden)) << bin << " links: " << line;
    }
  }
}

// Everything they load, directly or not (ldd). Debian's libopencv_core itself needs libGLX and
// libOpenGL (its OpenGL interop), so those may appear; OSMesa and the stack's libraries may not.
TEST(ImageryIndependence, LoadsNoOsMesaAndNoStackLibrary) {
  const std::regex forbidden(R"((OSMesa|imav_sim|imav_common|imav_detector|imav_pnp))", std::regex::icase);
  for (const char* bin : kBinaries) {
    const std::string ldd = Shell(std::string("ldd '") + bin + "'");
    ASSERT_NE(ldd.find("libopencv_core"), std::string::npos) << "ldd output looks wrong:\n" << ldd;
    std::istringstream lines(ldd);
    for (std::string line; std::getline(lines, line);) {
      EXPECT_FALSE(std::regex_search(line, forbidden)) << bin << " loads: " << line;
    }
  }
}

TEST(ImageryIndependence, UsesNoSymbolOfTheStackOrOfOpenGl) {
  for (const char* bin : kBinaries) {
    const std::string syms = Shell(std::string("nm -D -C '") + bin + "'");
    ASSERT_NE(syms.find("imav::imagery"), std::string::npos) << "nm output looks wrong for " << bin;
    std::istringstream lines(syms);
    for (std::string line; std::getline(lines, line);) {
      if (line.find("imav::") != std::string::npos) {
        EXPECT_TRUE(line.find("imav::imagery::") != std::string::npos || line.find("imav::codec::") != std::string::npos)
            << bin << ": " << line;
      }
      EXPECT_EQ(line.find("OSMesa"), std::string::npos) << bin << ": " << line;
      // Undefined (imported) OpenGL entry points: "U glClear" and the like.
      EXPECT_FALSE(std::regex_search(line, std::regex(R"(\bU (gl|egl|glX|OSMesa)[A-Z]\w*)"))) << bin << ": " << line;
    }
  }
}

TEST(ImageryIndependence, SourcesIncludeNoStackHeaderAndCMakeLinksNoStackTarget) {
  const std::filesystem::path root(IMAGERY_SOURCE_DIR);
  const std::regex include(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  const std::regex forbidden(R"(^(imav_sim|imav_common|imav_detector|imav_pnp|GL/|EGL/|osmesa|OSMesa))");
  int files = 0;
  for (const char* dir : {"src", "include"}) {
    for (const auto& e : std::filesystem::recursive_directory_iterator(root / dir)) {
      if (!e.is_regular_file()) continue;
      ++files;
      std::ifstream in(e.path());
      for (std::string line; std::getline(in, line);) {
        std::smatch m;
        if (std::regex_search(line, m, include)) {
          EXPECT_FALSE(std::regex_search(m[1].str(), forbidden)) << e.path() << ": " << line;
        }
      }
    }
  }
  EXPECT_GE(files, 10);
  std::ifstream cm(root / "CMakeLists.txt");
  std::stringstream ss;
  ss << cm.rdbuf();
  const std::string cmake = ss.str();
  // Every target_link_libraries and find_package of the generator names none of them.
  const std::regex call(R"((target_link_libraries|find_package)\s*\(([^)]*)\))");
  const std::regex bad(R"(imav_sim|imav_common|imav_detector|OSMesa|osmesa|OpenGL|\bGL\b)");
  int calls = 0;
  for (std::sregex_iterator it(cmake.begin(), cmake.end(), call), end; it != end; ++it) {
    ++calls;
    EXPECT_FALSE(std::regex_search((*it)[2].str(), bad)) << (*it)[0].str();
  }
  EXPECT_GE(calls, 5);
}

}  // namespace
