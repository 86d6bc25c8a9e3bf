#include "sonar/refraction.hpp"

#include <algorithm>
#include <cmath>

#include "acoustics/eigenrays.hpp"

namespace sonarsim::sonar {

namespace {
// Nodes across the horizontal extent; twice as many rows span it up and down.
// At a 50 m range the step is 0.24 m, where a 3 s⁻¹ gradient's warp strays
// from linear by 10⁻⁵ m (MODEL.md, "Refraction", Accuracy).
constexpr int kColumns = 256;
constexpr double kDepthQuantum = 0.01;  // m
}  // namespace

render::RefractionTable refractionTable(const acoustics::SoundSpeedProfile& profile, double sourceDepth,
                                        double assumedSpeed, double extent) {
    acoustics::EigenrayGridSpec spec;
    spec.sourceDepth = sourceDepth;
    spec.columns = kColumns;
    spec.rows = 2 * kColumns;
    spec.step = extent / (kColumns - 1);
    // The sonar lies halfway between two rows: no row is level with it, where
    // only a level ray, which the fan never holds, would arrive straight.
    spec.firstDepth = sourceDepth - (kColumns - 0.5) * spec.step;
    const acoustics::EigenrayGrid grid = acoustics::traceEigenrays(profile, spec);

    render::RefractionTable t;
    t.columns = spec.columns;
    t.rows = spec.rows;
    t.step = spec.step;
    t.firstDepth = spec.firstDepth;
    t.sourceDepth = sourceDepth;
    t.texels.assign(4u * t.columns * t.rows, 0.0f);
    for (int row = 0; row < t.rows; ++row) {
        const double dz = spec.firstDepth + row * spec.step - sourceDepth;  // positive down
        int lastReached = -1;
        for (int col = 0; col < t.columns; ++col) {
            const acoustics::Eigenray& e = grid.at(col, row);
            float* texel = &t.texels[4u * (static_cast<std::size_t>(row) * t.columns + col)];
            if (!e.reached) continue;
            const double x = col * spec.step, straight = std::atan2(-dz, x);
            texel[0] = float(assumedSpeed * e.time - std::hypot(x, dz));
            texel[1] = float(e.launch - straight);
            texel[2] = float(e.arrival - straight);
            texel[3] = 1.0f;
            // A shadowed node takes its nearest reached neighbour's warp, so that a
            // triangle across the edge is not dragged towards a meaningless value.
            for (int k = lastReached + 1; k < col; ++k) {
                const int from = lastReached >= 0 && k - lastReached < col - k ? lastReached : col;
                std::copy_n(&t.texels[4u * (static_cast<std::size_t>(row) * t.columns + from)], 3,
                            &t.texels[4u * (static_cast<std::size_t>(row) * t.columns + k)]);
            }
            lastReached = col;
        }
        for (int k = lastReached + 1; lastReached >= 0 && k < t.columns; ++k)
            std::copy_n(&t.texels[4u * (static_cast<std::size_t>(row) * t.columns + lastReached)], 3,
                        &t.texels[4u * (static_cast<std::size_t>(row) * t.columns + k)]);
    }
    // Rows above the surface take the first row in the water whole: the
    // shader cuts at the surface itself, from each fragment's true depth,
    // and the nodes beside it must not drag the warp there.
    const int wet = std::max(0, static_cast<int>(std::ceil(-spec.firstDepth / spec.step)));
    for (int row = 0; row < std::min(wet, t.rows); ++row)
        std::copy_n(&t.texels[4u * static_cast<std::size_t>(std::min(wet, t.rows - 1)) * t.columns], 4u * t.columns,
                    &t.texels[4u * static_cast<std::size_t>(row) * t.columns]);
    return t;
}

bool Refraction::bends(const acoustics::AcousticConfig& c) {
    return c.refraction && c.profile && !c.profile->isoSpeed() && c.surfaceZ;
}

std::optional<Refraction> Refraction::forConfig(const acoustics::AcousticConfig& c, double assumedSpeed,
                                                double maxRange) {
    if (!bends(c)) return std::nullopt;
    // The table reaches past max_range by the most a slower path can stretch
    // a range, and a margin for the grazing pixels the binner still reads.
    const double extent = 1.2 * maxRange * c.profile->maxSpeed() / c.profile->minSpeed();
    return Refraction(*c.profile, *c.surfaceZ, assumedSpeed, extent);
}

Refraction::Refraction(acoustics::SoundSpeedProfile profile, double surfaceZ, double assumedSpeed, double extent)
    : profile_(std::move(profile)), surfaceZ_(surfaceZ), assumedSpeed_(assumedSpeed), extent_(extent) {}

double Refraction::step() const { return extent_ / (kColumns - 1); }

const render::RefractionTable* Refraction::update(double sonarZ) {
    // Above the surface a sonar is at depth 0: it has no water to see through there.
    const double depth = std::round(std::max(0.0, surfaceZ_ - sonarZ) / kDepthQuantum) * kDepthQuantum;
    if (builtDepth_ == depth) return nullptr;
    table_ = refractionTable(profile_, depth, assumedSpeed_, extent_);
    builtDepth_ = depth;
    return &table_;
}

std::optional<scene::SubdivisionStats> subdivideForRefraction(
    osg::Node& sceneRoot, const std::vector<const acoustics::AcousticConfig*>& sonars) {
    std::optional<double> edge;
    for (const auto* c : sonars)
        if (Refraction::bends(*c)) edge = std::min(edge.value_or(c->refractionMaxEdge), c->refractionMaxEdge);
    if (!edge) return std::nullopt;
    return scene::subdivideLongEdges(sceneRoot, *edge);
}

}  // namespace sonarsim::sonar
