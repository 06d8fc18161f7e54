// Procedural reflectance textures (seeded): walls (plaster, boards, bricks, panels, corrugated
// sheet) and grounds (concrete, paving, deck boards, steel plate, grass, carpet). Linear reflectance
// around a base colour; the variation's amplitude is part of the recipe.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>

#include "imav_imagery/scene.h"

namespace imav::imagery {

enum class WallTexture { kPlaster, kBoards, kBricks, kPanels, kCorrugated, kCount };
enum class GroundTexture { kConcrete, kPaving, kDeck, kSteel, kGrass, kCarpet, kCount };

std::string Name(WallTexture t);
std::string Name(GroundTexture t);

// `size_m` is the texture's extent (it wraps); `metres_per_texel` its resolution.
std::shared_ptr<Texture> MakeWallTexture(WallTexture kind, const Rgb& base, double contrast, double width_m,
                                         double height_m, double metres_per_texel, std::mt19937_64* rng);
std::shared_ptr<Texture> MakeGroundTexture(GroundTexture kind, const Rgb& base, double contrast, double size_m,
                                           double metres_per_texel, std::mt19937_64* rng);
// Smooth noise in [-1, 1] (sum of octaves of bicubic value noise), `feature_texels` the largest scale.
cv::Mat FractalNoise(cv::Size size, double feature_texels, int octaves, std::mt19937_64* rng);

// sRGB-like HSV (degrees, 0-1, 0-1) to linear reflectance (gamma 2.2).
Rgb LinearFromHsv(double h_deg, double s, double v);

}  // namespace imav::imagery
