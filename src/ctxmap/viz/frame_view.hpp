#pragma once
// One recorded frame as a person checks it: the image, its ground-truth instance mask blended over
// it with ids, and every laser point projected into the image (coloured by the instance its beam
// hit), which shows at a glance whether laser, camera and masks agree.

#include <opencv2/core.hpp>

#include "ctxmap/io/recording.hpp"

namespace ctxmap::viz {

// Throws core::Error when the frame has no image.
cv::Mat render_frame_view(const io::Recording& recording, std::size_t frame);

}  // namespace ctxmap::viz
