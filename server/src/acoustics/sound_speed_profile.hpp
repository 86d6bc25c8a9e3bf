// The water column: sound speed against depth, horizontally stratified.
// Equations and sources: MODEL.md, "The water column".
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace sonarsim::acoustics {

struct ProfilePoint {
    double depth = 0.0;  // m below the sea surface
    double speed = 0.0;  // m/s
};

// A profile's point given as water properties (Mackenzie 1981 gives its speed).
struct WaterSample {
    double depth = 0.0;        // m
    double temperature = 0.0;  // °C
    double salinity = 35.0;    // ppt
};

// Sound speed linear in depth between the points and constant beyond the
// first and the last: each layer is a linear gradient, whose rays are arcs
// of circles (MODEL.md). Built only through fromPoints, which validates.
class SoundSpeedProfile {
public:
    // Throws std::invalid_argument naming the point at fault (`where[i]`, or
    // "<source> point <i + 1>"): fewer than two points, depths not strictly
    // increasing or below 0, speeds outside [kMinSoundSpeed, kMaxSoundSpeed].
    static SoundSpeedProfile fromPoints(std::vector<ProfilePoint> points, const std::string& source = "profile",
                                        const std::vector<std::string>& where = {});
    static SoundSpeedProfile fromWater(const std::vector<WaterSample>& samples, const std::string& source = "profile",
                                       const std::vector<std::string>& where = {});

    double speedAt(double depth) const;
    // True when every point has the same speed: rays are straight and the
    // renderer needs no warp.
    bool isoSpeed() const;
    double minSpeed() const;
    double maxSpeed() const;
    const std::vector<ProfilePoint>& points() const { return points_; }

    bool operator==(const SoundSpeedProfile& o) const;

private:
    std::vector<ProfilePoint> points_;
};

// Reads a sound-velocity-profile file, the format found from its first line:
// - CARIS SVP (`[SVP_VERSION_2]`; the first section's depth/speed rows);
// - Kongsberg ASVP (a `( SoundVelocity ...)` header, then depth/speed rows);
// - two-column text: `depth speed` per line, separated by blanks, a comma or
//   a semicolon, `#` starting a comment.
// Throws std::invalid_argument naming the file and the line at fault.
SoundSpeedProfile readSvpFile(const std::filesystem::path& file);

}  // namespace sonarsim::acoustics
