#include "output/png_writer.hpp"

#include <stdexcept>
#include <string>

#include <png.h>

namespace sonarsim::output {

void writePng(const std::filesystem::path& file, const cv::Mat& bgr) {
    if (bgr.type() != CV_8UC3 || bgr.empty()) throw std::invalid_argument("writePng takes a non-empty CV_8UC3 image");
    // libpng's simplified API: no error callbacks to unwind through.
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    image.width = png_uint_32(bgr.cols);
    image.height = png_uint_32(bgr.rows);
    image.format = PNG_FORMAT_BGR;
    const std::string name = file.string();
    if (!png_image_write_to_file(&image, name.c_str(), 0, bgr.data, png_int_32(bgr.step[0]), nullptr))
        throw std::runtime_error("cannot write " + name + ": " + image.message);
}

}  // namespace sonarsim::output
