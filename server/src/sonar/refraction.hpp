// Refraction for one fan of beams: the water column's eigenrays from the
// sonar's depth, as the table the renderer warps vertices with
// (render/refraction_table.hpp). MODEL.md, "Refraction".
#pragma once

#include <optional>
#include <vector>

#include <osg/Node>

#include "acoustics/acoustic_config.hpp"
#include "render/refraction_table.hpp"
#include "scene/subdivision.hpp"

namespace sonarsim::sonar {

// The table for a sonar `sourceDepth` below the surface that converts travel
// times at `assumedSpeed` (c0, its sound_speed), over `extent` metres of
// horizontal distance and as far up and down.
render::RefractionTable refractionTable(const acoustics::SoundSpeedProfile& profile, double sourceDepth,
                                        double assumedSpeed, double extent);

class Refraction {
public:
    // Whether a sonar of this config bends rays: a profile of more than one
    // speed, with refraction on.
    static bool bends(const acoustics::AcousticConfig& config);
    // Nothing when the config bends no ray: no profile, refraction off, or
    // one speed at every depth (then rays are straight and cost nothing).
    static std::optional<Refraction> forConfig(const acoustics::AcousticConfig& config, double assumedSpeed,
                                               double maxRange);

    // The table for a sonar at world height `sonarZ`, or null when the last
    // one still holds: it is rebuilt when the sonar's depth, taken to the
    // centimetre, changes.
    const render::RefractionTable* update(double sonarZ);
    // Metres between the table's nodes: how finely a shadow edge is placed.
    double step() const;

private:
    Refraction(acoustics::SoundSpeedProfile profile, double surfaceZ, double assumedSpeed, double extent);

    acoustics::SoundSpeedProfile profile_;
    double surfaceZ_, assumedSpeed_, extent_;
    std::optional<double> builtDepth_;
    render::RefractionTable table_;
};

// Splits the scene's triangles to the finest refraction_max_edge among the
// sonars that bend rays (scene/subdivision.hpp), before any renders it;
// nothing if none does, so a scene in uniform water keeps its triangles.
std::optional<scene::SubdivisionStats> subdivideForRefraction(
    osg::Node& sceneRoot, const std::vector<const acoustics::AcousticConfig*>& sonars);

}  // namespace sonarsim::sonar
