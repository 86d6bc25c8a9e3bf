#include "output/npy_writer.hpp"

#include <fstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace sonarsim::output {

namespace {
std::ofstream openOut(const std::filesystem::path& file) {
    std::ofstream out(file, std::ios::binary);
    if (!out) throw std::runtime_error("cannot write " + file.string());
    return out;
}
}  // namespace

void writeNpyArray(const std::filesystem::path& file, const std::string& descr, const std::string& shape,
                   const void* data, std::size_t bytes) {
    std::string header = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape + ", }";
    // The magic, version, length and header together are a multiple of 64 bytes.
    const size_t preamble = 10;
    header.append(63 - (preamble + header.size()) % 64, ' ');
    header.push_back('\n');
    const auto len = static_cast<std::uint16_t>(header.size());
    std::ofstream out = openOut(file);
    out.write("\x93NUMPY\x01\x00", 8);
    const char lenBytes[2] = {static_cast<char>(len & 0xff), static_cast<char>(len >> 8)};
    out.write(lenBytes, 2);
    out.write(header.data(), static_cast<std::streamsize>(header.size()));
    out.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
    if (!out) throw std::runtime_error("cannot write " + file.string());
}

void writeNpy(const sonar::SonarFrame& frame, const std::filesystem::path& file) {
    static_assert(sizeof(float) == 4, "float32 expected");
    writeNpyArray(file, "<f4", "(" + std::to_string(frame.beams()) + ", " + std::to_string(frame.bins()) + ")",
                  frame.data.data(), frame.data.size() * sizeof(float));
}

void writeMetadataJson(const sonar::SonarFrame& f, const std::filesystem::path& file) {
    const auto& p = f.sonarPose.Pos();
    const auto& q = f.sonarPose.Rot();
    nlohmann::json j = {
        {"ping_number", f.pingNumber},
        {"timestamp", f.timestamp},
        {"sound_speed", f.soundSpeed},
        {"frequency", f.frequency},
        {"beam_width", f.beamWidth},
        {"aperture", f.aperture},
        {"bin_length", f.binLength},
        {"sonar_pose", {{"position", {p.X(), p.Y(), p.Z()}}, {"orientation_wxyz", {q.W(), q.X(), q.Y(), q.Z()}}}},
        {"beam_azimuths", f.beamAzimuths},
        {"bin_ranges", f.binRanges},
        {"shape", {f.beams(), f.bins()}},
        {"dtype", "float32"},
        {"order", "beam-major: data[beam][bin]"},
    };
    std::ofstream out = openOut(file);
    out << j.dump(1) << '\n';
}

}  // namespace sonarsim::output
