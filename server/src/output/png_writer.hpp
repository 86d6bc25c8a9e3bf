// Writes 8-bit colour images as PNG, through libpng. OpenCV's imgcodecs
// would do it too, but on Debian it links GDAL and a hundred more libraries
// that the daemon's image would then have to carry.
#pragma once

#include <filesystem>

#include <opencv2/core.hpp>

namespace sonarsim::output {

// `bgr`: CV_8UC3, blue, green, red as OpenCV orders them. Throws
// std::runtime_error naming the file and libpng's reason when it fails.
void writePng(const std::filesystem::path& file, const cv::Mat& bgr);

}  // namespace sonarsim::output
