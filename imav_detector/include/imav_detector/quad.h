// Quadrilaterals in image coordinates (u right, v down): ordering, the rectangle test of the shape
// filter, areas and overlaps.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "imav_detector/detector_options.h"

namespace imav::detector {

using Quad = std::array<cv::Point2d, 4>;

// Reorders a convex quadrilateral to top-left, top-right, bottom-right, bottom-left as seen on the
// screen: clockwise (positive area with v down), starting at the left end of the highest side.
Quad OrderQuad(const Quad& q);

// Signed area (positive when clockwise on the screen) and convexity.
double QuadArea(const Quad& q);
bool IsConvex(const Quad& q);

// The quadrilateral approximating a closed contour (its convex hull, simplified by approxPolyDP
// with a tolerance of about `epsilon_ratio` of the perimeter). False when no 4-gon fits.
bool QuadFromContour(const std::vector<cv::Point>& contour, double epsilon_ratio, std::vector<cv::Point>* hull,
                     std::vector<cv::Point>* poly, Quad* quad);

// The shape filter's rectangle test: convex, interior angles and side ratio within the options.
bool IsPlausibleRectangle(const Quad& q, const DetectorOptions& options);

// Intersection over union of two convex quadrilaterals.
double QuadIou(const Quad& a, const Quad& b);

// True when p lies inside the convex, clockwise quadrilateral q.
bool InsideQuad(const Quad& q, const cv::Point2d& p);

// q scaled about its centroid by `factor`.
Quad ScaleQuad(const Quad& q, double factor);

}  // namespace imav::detector
