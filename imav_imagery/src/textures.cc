#include "imav_imagery/textures.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace imav::imagery {
namespace {

double Uniform(std::mt19937_64* rng, double a, double b) { return std::uniform_real_distribution<double>(a, b)(*rng); }
double Normal(std::mt19937_64* rng, double sigma) { return std::normal_distribution<double>(0.0, sigma)(*rng); }

// Periodic value noise: a random grid of `cells` cells, wrapped two cells each side, bicubic, the
// centre kept (so it tiles; exactly when `size` is a multiple of `cells`).
cv::Mat PeriodicNoise(cv::Size size, cv::Size cells, std::mt19937_64* rng) {
  cells.width = std::max(2, cells.width), cells.height = std::max(2, cells.height);
  constexpr int kPad = 2;
  cv::Mat grid(cells.height + 2 * kPad, cells.width + 2 * kPad, CV_32F);
  std::vector<float> values(static_cast<size_t>(cells.area()));
  for (auto& v : values) v = static_cast<float>(Uniform(rng, -1.0, 1.0));
  for (int j = 0; j < grid.rows; ++j) {
    for (int i = 0; i < grid.cols; ++i) {
      const int jj = (j - kPad + cells.height) % cells.height, ii = (i - kPad + cells.width) % cells.width;
      grid.at<float>(j, i) = values[static_cast<size_t>(jj) * cells.width + ii];
    }
  }
  const double fx = static_cast<double>(size.width) / cells.width, fy = static_cast<double>(size.height) / cells.height;
  const int px = static_cast<int>(std::lround(kPad * fx)), py = static_cast<int>(std::lround(kPad * fy));
  cv::Mat big;
  cv::resize(grid, big, cv::Size(size.width + 2 * px, size.height + 2 * py), 0, 0, cv::INTER_CUBIC);
  return big(cv::Rect(px, py, size.width, size.height)).clone();
}

// Reflectance = base * (1 + m), m a CV_32F modulation; clamped to [0.01, 0.95].
cv::Mat Modulate(const Rgb& base, const cv::Mat& m) {
  cv::Mat out(m.size(), CV_32FC3);
  for (int j = 0; j < m.rows; ++j) {
    const float* s = m.ptr<float>(j);
    cv::Vec3f* d = out.ptr<cv::Vec3f>(j);
    for (int i = 0; i < m.cols; ++i) {
      for (int c = 0; c < 3; ++c) d[i][c] = std::clamp(base[c] * (1.0f + s[i]), 0.01f, 0.95f);
    }
  }
  return out;
}

// Darkens lines of `width` texels every `period` texels along x (vertical lines) into m.
void Lines(cv::Mat* m, double period, double width, double offset, float depth, bool vertical) {
  for (int j = 0; j < m->rows; ++j) {
    float* row = m->ptr<float>(j);
    for (int i = 0; i < m->cols; ++i) {
      const double x = vertical ? i : j;
      const double f = std::fmod(x + offset + 1e6 * period, period);
      if (f < width) row[i] = (1.0f + row[i]) * (1.0f - depth) - 1.0f;
    }
  }
}

}  // namespace

std::string Name(WallTexture t) {
  switch (t) {
    case WallTexture::kPlaster: return "plaster";
    case WallTexture::kBoards: return "boards";
    case WallTexture::kBricks: return "bricks";
    case WallTexture::kPanels: return "panels";
    case WallTexture::kCorrugated: return "corrugated";
    default: return "?";
  }
}

std::string Name(GroundTexture t) {
  switch (t) {
    case GroundTexture::kConcrete: return "concrete";
    case GroundTexture::kPaving: return "paving";
    case GroundTexture::kDeck: return "deck";
    case GroundTexture::kSteel: return "steel";
    case GroundTexture::kGrass: return "grass";
    case GroundTexture::kCarpet: return "carpet";
    default: return "?";
  }
}

Rgb LinearFromHsv(double h_deg, double s, double v) {
  h_deg = std::fmod(std::fmod(h_deg, 360.0) + 360.0, 360.0);
  const double c = v * s, x = c * (1.0 - std::abs(std::fmod(h_deg / 60.0, 2.0) - 1.0)), m = v - c;
  double r = 0, g = 0, b = 0;
  const int sector = static_cast<int>(h_deg / 60.0);
  switch (sector) {
    case 0: r = c, g = x; break;
    case 1: r = x, g = c; break;
    case 2: g = c, b = x; break;
    case 3: g = x, b = c; break;
    case 4: r = x, b = c; break;
    default: r = c, b = x; break;
  }
  auto lin = [](double u) { return static_cast<float>(std::pow(std::clamp(u, 0.0, 1.0), 2.2)); };
  return Rgb(lin(r + m), lin(g + m), lin(b + m));
}

cv::Mat FractalNoise(cv::Size size, double feature_texels, int octaves, std::mt19937_64* rng) {
  cv::Mat sum = cv::Mat::zeros(size, CV_32F);
  double amp = 1.0, total = 0.0, feature = feature_texels;
  for (int o = 0; o < octaves && feature >= 1.5; ++o, feature *= 0.5, amp *= 0.5) {
    const cv::Size cells(std::max(2, static_cast<int>(std::lround(size.width / feature))),
                         std::max(2, static_cast<int>(std::lround(size.height / feature))));
    sum += amp * PeriodicNoise(size, cells, rng);
    total += amp;
  }
  return sum / std::max(1e-9, total);
}

std::shared_ptr<Texture> MakeWallTexture(WallTexture kind, const Rgb& base, double contrast, double width_m,
                                         double height_m, double mpt, std::mt19937_64* rng) {
  const cv::Size size(static_cast<int>(std::ceil(width_m / mpt)), static_cast<int>(std::ceil(height_m / mpt)));
  cv::Mat m = static_cast<float>(contrast * 0.5) * FractalNoise(size, 0.5 / mpt, 6, rng);
  switch (kind) {
    case WallTexture::kPlaster:
      m += static_cast<float>(contrast * 0.5) * FractalNoise(size, 0.04 / mpt, 3, rng);
      break;
    case WallTexture::kBoards: {
      const bool vertical = Uniform(rng, 0, 1) < 0.5;
      const double board = Uniform(rng, 0.10, 0.25) / mpt;
      const int n = static_cast<int>((vertical ? size.width : size.height) / board) + 2;
      std::vector<float> offset(n);
      for (auto& o : offset) o = static_cast<float>(Normal(rng, contrast));
      // Grain along the boards: noise stretched 8 x along them.
      const cv::Size small(vertical ? size.width : std::max(2, size.width / 8), vertical ? std::max(2, size.height / 8) : size.height);
      cv::Mat grain = FractalNoise(small, 0.02 / mpt, 3, rng), g;
      cv::resize(grain, g, size, 0, 0, cv::INTER_LINEAR);
      for (int j = 0; j < size.height; ++j) {
        float* row = m.ptr<float>(j);
        const float* gr = g.ptr<float>(j);
        for (int i = 0; i < size.width; ++i) {
          const int b = static_cast<int>((vertical ? i : j) / board);
          row[i] += offset[b] + static_cast<float>(0.6 * contrast) * gr[i];
        }
      }
      Lines(&m, board, std::max(1.0, 0.008 / mpt), 0.0, static_cast<float>(Uniform(rng, 0.2, 0.45)), vertical);
      break;
    }
    case WallTexture::kBricks: {
      const double bw = 0.225 / mpt, bh = 0.075 / mpt, mortar = std::max(1.0, 0.01 / mpt);
      const float mortar_gain = static_cast<float>(Uniform(rng, -0.25, 0.25));
      const int rows = static_cast<int>(size.height / bh) + 2, cols = static_cast<int>(size.width / bw) + 3;
      std::vector<float> offset(static_cast<size_t>(rows) * cols);
      for (auto& o : offset) o = static_cast<float>(Normal(rng, contrast));
      for (int j = 0; j < size.height; ++j) {
        float* row = m.ptr<float>(j);
        const int r = static_cast<int>(j / bh);
        const double shift = (r % 2) * 0.5 * bw;
        for (int i = 0; i < size.width; ++i) {
          const double x = i + shift;
          const int c = static_cast<int>(x / bw);
          const bool in_mortar = std::fmod(j, bh) < mortar || std::fmod(x, bw) < mortar;
          row[i] += in_mortar ? mortar_gain : offset[static_cast<size_t>(r) * cols + c];
        }
      }
      break;
    }
    case WallTexture::kPanels: {
      const double pw = Uniform(rng, 0.6, 1.25) / mpt;
      Lines(&m, pw, std::max(1.0, 0.008 / mpt), Uniform(rng, 0, pw), static_cast<float>(Uniform(rng, 0.25, 0.5)), true);
      m += static_cast<float>(contrast * 0.4) * FractalNoise(size, 0.05 / mpt, 3, rng);
      break;
    }
    case WallTexture::kCorrugated: {
      const double period = Uniform(rng, 0.06, 0.13) / mpt;
      const float amp = static_cast<float>(contrast * 1.5);
      for (int j = 0; j < size.height; ++j) {
        float* row = m.ptr<float>(j);
        for (int i = 0; i < size.width; ++i) row[i] += amp * static_cast<float>(std::sin(2.0 * M_PI * i / period));
      }
      break;
    }
    default: break;
  }
  return Texture::FromImage(Modulate(base, m), mpt);
}

std::shared_ptr<Texture> MakeGroundTexture(GroundTexture kind, const Rgb& base, double contrast, double size_m, double mpt,
                                           std::mt19937_64* rng) {
  const int n = static_cast<int>(std::ceil(size_m / mpt));
  const cv::Size size(n, n);
  cv::Mat m = static_cast<float>(contrast * 0.6) * FractalNoise(size, 1.0 / mpt, 7, rng);
  switch (kind) {
    case GroundTexture::kConcrete: {
      cv::Mat speck = FractalNoise(size, 3.0, 1, rng);
      m += static_cast<float>(contrast * 0.5) * speck;
      break;
    }
    case GroundTexture::kPaving: {
      const double tile = size_m / std::round(size_m / Uniform(rng, 0.3, 0.6)) / mpt;
      const int k = static_cast<int>(std::round(n / tile)) + 1;
      std::vector<float> offset(static_cast<size_t>(k) * k);
      for (auto& o : offset) o = static_cast<float>(Normal(rng, 0.7 * contrast));
      for (int j = 0; j < n; ++j) {
        float* row = m.ptr<float>(j);
        for (int i = 0; i < n; ++i) row[i] += offset[static_cast<size_t>(j / tile) * k + static_cast<size_t>(i / tile)];
      }
      const float depth = static_cast<float>(Uniform(rng, 0.2, 0.4));
      Lines(&m, tile, std::max(1.0, 0.01 / mpt), 0, depth, true);
      Lines(&m, tile, std::max(1.0, 0.01 / mpt), 0, depth, false);
      break;
    }
    case GroundTexture::kDeck: {
      const double board = size_m / std::round(size_m / Uniform(rng, 0.1, 0.2)) / mpt;
      const int k = static_cast<int>(n / board) + 2;
      std::vector<float> offset(k);
      for (auto& o : offset) o = static_cast<float>(Normal(rng, contrast));
      for (int j = 0; j < n; ++j) {
        float* row = m.ptr<float>(j);
        for (int i = 0; i < n; ++i) row[i] += offset[static_cast<size_t>(i / board)];
      }
      Lines(&m, board, std::max(1.0, 0.008 / mpt), 0, static_cast<float>(Uniform(rng, 0.3, 0.5)), true);
      break;
    }
    case GroundTexture::kSteel: {
      const double period = size_m / std::round(size_m / 0.03) / mpt;
      const float amp = static_cast<float>(0.8 * contrast);
      for (int j = 0; j < n; ++j) {
        float* row = m.ptr<float>(j);
        for (int i = 0; i < n; ++i) {
          const double a = std::sin(2 * M_PI * (i + j) / period), b = std::sin(2 * M_PI * (i - j) / period);
          row[i] += amp * static_cast<float>(a * b > 0.7 ? 1.0 : 0.0);
        }
      }
      break;
    }
    case GroundTexture::kGrass: {
      m += static_cast<float>(contrast) * FractalNoise(size, 4.0, 2, rng);
      break;
    }
    case GroundTexture::kCarpet: {
      m += static_cast<float>(0.5 * contrast) * FractalNoise(size, 2.0, 1, rng);
      break;
    }
    default: break;
  }
  return Texture::FromImage(Modulate(base, m), mpt);
}

}  // namespace imav::imagery
