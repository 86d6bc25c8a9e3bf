#include "output/fan_image.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "output/png_writer.hpp"

namespace sonarsim::output {

void writeFanImage(const sonar::SonarFrame& f, const std::filesystem::path& file, const FanImageStyle& style) {
    const int beams = static_cast<int>(f.beams()), bins = static_cast<int>(f.bins());
    if (beams == 0 || bins == 0) throw std::invalid_argument("fan image of an empty frame");
    const double rMin = f.binRanges.front() - f.binLength / 2.0;
    const double rMax = f.binRanges.back() + f.binLength / 2.0;
    const double a0 = f.beamAzimuths.front() - f.beamWidth / 2.0;
    const double a1 = f.beamAzimuths.back() + f.beamWidth / 2.0;

    // Bounding box of the fan in units of max range (x starboard, y forward).
    double xMin = 0, xMax = 0, yMin = 0, yMax = 0;
    for (int i = 0; i <= 720; ++i) {
        const double a = a0 + (a1 - a0) * i / 720.0;
        xMin = std::min(xMin, std::sin(a));
        xMax = std::max(xMax, std::sin(a));
        yMin = std::min(yMin, std::cos(a));
        yMax = std::max(yMax, std::cos(a));
    }
    const double scale = style.rangePixels;
    const int width = std::max(1, static_cast<int>(std::ceil((xMax - xMin) * scale)));
    const int height = std::max(1, static_cast<int>(std::ceil((yMax - yMin) * scale)));

    // Intensity in dB below the peak, mapped to 0..255.
    const float peak = *std::max_element(f.data.begin(), f.data.end());
    cv::Mat db(beams, bins, CV_32F);
    for (int b = 0; b < beams; ++b)
        for (int k = 0; k < bins; ++k) {
            const float v = f.data[static_cast<size_t>(b) * bins + k];
            const double rel = peak > 0 && v > 0 ? 10.0 * std::log10(v / peak) : -style.dynamicRangeDb;
            db.at<float>(b, k) = static_cast<float>(255.0 * std::clamp(1.0 + rel / style.dynamicRangeDb, 0.0, 1.0));
        }

    // For each output pixel, the (bin, beam) coordinate to sample.
    cv::Mat mapX(height, width, CV_32F), mapY(height, width, CV_32F), outside(height, width, CV_8U);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const double px = xMin + (x + 0.5) / scale, py = yMax - (y + 0.5) / scale;
            const double r = std::hypot(px, py) * rMax;
            const double a = std::atan2(px, py);
            const bool inside = r >= rMin && r <= rMax && a >= a0 && a <= a1;
            mapX.at<float>(y, x) = inside ? static_cast<float>((r - rMin) / (rMax - rMin) * bins - 0.5) : 0.f;
            mapY.at<float>(y, x) = inside ? static_cast<float>((a - a0) / (a1 - a0) * beams - 0.5) : 0.f;
            outside.at<unsigned char>(y, x) = inside ? 0 : 255;
        }
    cv::Mat fan, fan8, colour;
    // Outside the fan the maps point far off the grid; at its rim they point
    // half a cell out, where replicating the edge keeps outer beams and bins
    // (and the ±180° seam of a 360° fan) from being blended with black.
    cv::remap(db, fan, mapX, mapY, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    fan.setTo(0, outside);
    fan.convertTo(fan8, CV_8U);
    cv::applyColorMap(fan8, colour, cv::COLORMAP_INFERNO);
    writePng(file, colour);
}

}  // namespace sonarsim::output
