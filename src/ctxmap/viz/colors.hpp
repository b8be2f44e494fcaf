#pragma once
// Colour tables shared by every figure, so a class or movability has one colour everywhere.

#include <opencv2/core.hpp>

#include "ctxmap/core/semantics.hpp"

namespace ctxmap::viz {

cv::Scalar movability_color(core::Movability m);  // BGR
cv::Scalar instance_color(int id);                // distinct, stable per id

}  // namespace ctxmap::viz
