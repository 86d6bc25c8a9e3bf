#include "acoustics/eigenrays.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sonarsim::acoustics {

namespace {

constexpr double kHalfPi = 1.57079632679489661923;

// log1p(x) / x, exact in the limit x → 0.
double log1pRatio(double x) { return x == 0.0 ? 1.0 : std::log1p(x) / x; }

double sine(double p, double c) { return std::sqrt(std::max(0.0, 1.0 - p * p * c * c)); }

// A ray's crossing of one grid row.
struct Crossing {
    int row = 0, branch = 0;  // the row crossed, and the turns the ray had taken
    int ray = 0;              // its place in the fan
    double x = 0.0, time = 0.0, launch = 0.0, arrival = 0.0;
};

}  // namespace

RayStep layerStep(double p, double c1, double c2, double dz) {
    // With s = sin β = √(1 − p²c²) and c linear in z (gradient g):
    //   dx = ∫ p c / s dz = (s1 − s2) / (p g),   dt = ∫ dz / (c s) = (1/g) ln(c2 (1 + s1) / (c1 (1 + s2)))
    // (MODEL.md). Both are rewritten without 1/g: s1 − s2 = p² (c1 + c2)(c2 − c1) / (s1 + s2),
    // and ln(1 + x) / x stays exact as x → 0, so a layer of no gradient is the straight ray.
    const double s1 = sine(p, c1), s2 = sine(p, c2), h = std::abs(dz), dc = c2 - c1;
    if (s1 + s2 == 0.0) return {};
    const double q = p * p * (c1 + c2) / ((s1 + s2) * (1.0 + s2));
    return {p * (c1 + c2) * h / (s1 + s2), h * (log1pRatio(dc / c1) / c1 + q * log1pRatio(q * dc))};
}

namespace {

// One ray's crossings of the grid rows, and how it ended: its number of
// turns and whether it reached the surface. Two neighbouring rays that end
// alike bound a patch of the grid reached in between.
struct RayPath {
    double beta = 0.0;                // grazing angle at launch, positive down
    std::vector<Crossing> crossings;  // in order along the ray
    int turns = 0;
    bool surfaced = false;
    int rowsBeforeTurn = -1;  // rows crossed before the first turn (-1: no turn)
    bool endsLike(const RayPath& o) const { return turns == o.turns && surfaced == o.surfaced; }
    bool turnsLike(const RayPath& o) const { return rowsBeforeTurn == o.rowsBeforeTurn; }
};

class Tracer {
public:
    Tracer(const SoundSpeedProfile& profile, const EigenrayGridSpec& spec) : profile_(profile), spec_(spec) {
        for (const auto& pt : profile.points()) nodes_.push_back(pt.depth);
        cs_ = profile.speedAt(spec.sourceDepth);
        xMax_ = (spec.columns - 1) * spec.step;
        zBottom_ = spec.firstDepth + (spec.rows - 1) * spec.step;
    }

    RayPath trace(double beta) const {
        const double step = spec_.step, zTop = spec_.firstDepth;
        RayPath r;
        r.beta = beta;
        const double p = std::cos(beta) / cs_;
        int dir = beta > 0 ? 1 : -1;
        double z = spec_.sourceDepth, x = 0.0, t = 0.0;
        for (int guard = 0; guard < 16 * (spec_.rows + static_cast<int>(nodes_.size()) + 8); ++guard) {
            // The next depth where something happens: a grid row, a profile node, the surface.
            double target = dir > 0 ? std::numeric_limits<double>::infinity() : 0.0;
            const double rowPos = (z - zTop) / step;
            const double nextRow = dir > 0 ? std::floor(rowPos + 1e-9) + 1 : std::ceil(rowPos - 1e-9) - 1;
            if (nextRow >= 0 && nextRow < spec_.rows) {
                const double d = zTop + nextRow * step;
                target = dir > 0 ? std::min(target, d) : std::max(target, d);
            }
            for (double d : nodes_)
                if (dir > 0 ? d > z && d < target : d < z && d > target) target = d;
            if (std::isinf(target)) break;  // below the grid and the profile: straight on, never back
            const double c1 = profile_.speedAt(z), c2 = profile_.speedAt(target);
            if (p * c2 >= 1.0) {
                // The ray turns where c = 1/p, before `target`.
                const double zt = c2 == c1 ? z : z + (1.0 / p - c1) / (c2 - c1) * (target - z);
                const RayStep s = layerStep(p, c1, 1.0 / p, zt - z);
                x += s.dx;
                t += s.dt;
                z = zt;
                dir = -dir;
                if (r.turns++ == 0) r.rowsBeforeTurn = static_cast<int>(r.crossings.size());
                continue;
            }
            const RayStep s = layerStep(p, c1, c2, target - z);
            x += s.dx;
            t += s.dt;
            z = target;
            const double row = (z - zTop) / step;
            if (std::abs(row - std::round(row)) < 1e-9 && row > -0.5 && row < spec_.rows - 0.5) {
                r.crossings.push_back({static_cast<int>(std::lround(row)), r.turns, 0, x, t, -beta,
                                       -dir * std::acos(std::min(1.0, p * c2))});
            }
            if (x > 1.25 * xMax_ + step) break;  // past the grid, with room for the rays that turn back into it
            if (z <= 0.0) {                      // at the surface: what follows is multipath
                r.surfaced = true;
                break;
            }
            if (z > zBottom_ && z > nodes_.back() && dir > 0) break;
        }
        return r;
    }

private:
    const SoundSpeedProfile& profile_;
    EigenrayGridSpec spec_;
    std::vector<double> nodes_;  // profile depths, where the gradient changes
    double cs_ = 0.0, xMax_ = 0.0, zBottom_ = 0.0;
};

// Halvings of the launch-angle step between two rays that end differently
// (a shadow edge, the surface): the gap narrows to 2⁻¹² of the fan's step.
// Between two that turn short of different rows, a fold lies between, whose
// sliver is filled from the nearest ray to it: 2⁻⁶ of the step.
constexpr int kEdgeRefinements = 12;
constexpr int kFoldRefinements = 6;

// Rays between `lo` and `hi` (exclusive, in launch order), bisecting towards
// where `same(lo, ray)` stops holding.
template <typename Same>
std::vector<RayPath> bisect(const Tracer& tracer, RayPath lo, RayPath hi, int levels, Same same) {
    std::vector<RayPath> below, above;  // rays after lo; rays before hi, last first
    for (int k = 0; k < levels; ++k) {
        RayPath mid = tracer.trace(0.5 * (lo.beta + hi.beta));
        if (same(lo, mid)) {
            below.push_back(mid);
            lo = std::move(mid);
        } else {
            above.push_back(mid);
            hi = std::move(mid);
        }
    }
    below.insert(below.end(), above.rbegin(), above.rend());
    return below;
}

}  // namespace

EigenrayGrid traceEigenrays(const SoundSpeedProfile& profile, const EigenrayGridSpec& spec) {
    if (spec.columns < 2 || spec.rows < 2 || !(spec.step > 0.0) || spec.rays < 3 || spec.rays % 2 == 0)
        throw std::invalid_argument("traceEigenrays: a grid of 2 × 2 nodes or more and an odd number of rays");
    const Tracer tracer(profile, spec);
    std::vector<RayPath> fan;
    for (int i = 0; i < spec.rays; ++i) {
        // Launch angles from straight up (β = −π/2) to straight down, denser
        // near the horizontal, where a small change of angle moves the ray far.
        const double u = -1.0 + 2.0 * i / (spec.rays - 1);
        RayPath next = tracer.trace(kHalfPi * u * std::abs(u));
        if (!fan.empty()) {
            std::vector<RayPath> between;
            if (!fan.back().endsLike(next))
                between = bisect(tracer, fan.back(), next, kEdgeRefinements,
                                 [](const RayPath& a, const RayPath& b) { return a.endsLike(b); });
            else if (!fan.back().turnsLike(next))
                between = bisect(tracer, fan.back(), next, kFoldRefinements,
                                 [](const RayPath& a, const RayPath& b) { return a.turnsLike(b); });
            fan.insert(fan.end(), std::make_move_iterator(between.begin()), std::make_move_iterator(between.end()));
        }
        fan.push_back(std::move(next));
    }

    // crossings[row][branch], each list in launch order
    std::vector<std::vector<std::vector<Crossing>>> crossings(static_cast<std::size_t>(spec.rows));
    for (std::size_t i = 0; i < fan.size(); ++i)
        for (Crossing c : fan[i].crossings) {
            auto& branches = crossings[static_cast<std::size_t>(c.row)];
            if (branches.size() <= static_cast<std::size_t>(c.branch)) branches.resize(c.branch + 1);
            c.ray = static_cast<int>(i);
            branches[c.branch].push_back(c);
        }

    EigenrayGrid grid;
    grid.spec = spec;
    grid.nodes.assign(static_cast<std::size_t>(spec.rows) * spec.columns, Eigenray{});
    const double step = spec.step;
    // The nodes of `row` between two crossings, interpolated in x; the earliest arrival stays.
    auto fill = [&](int row, const Crossing& a, const Crossing& b, bool gapsOnly) {
        const double lo = std::min(a.x, b.x), hi = std::max(a.x, b.x);
        const int c0 = std::max(0, static_cast<int>(std::ceil(lo / step - 1e-9))),
                  c1 = std::min(spec.columns - 1, static_cast<int>(std::floor(hi / step + 1e-9)));
        for (int col = c0; col <= c1; ++col) {
            const double w = hi > lo ? std::clamp((col * step - a.x) / (b.x - a.x), 0.0, 1.0) : 0.0;
            const double time = a.time + w * (b.time - a.time);
            Eigenray& n = grid.nodes[static_cast<std::size_t>(row) * spec.columns + col];
            if (n.reached && (gapsOnly || n.time <= time)) continue;
            n = {a.launch + w * (b.launch - a.launch), time, a.arrival + w * (b.arrival - a.arrival), true};
        }
    };
    for (int row = 0; row < spec.rows; ++row)
        for (const auto& branch : crossings[static_cast<std::size_t>(row)])
            for (std::size_t k = 1; k < branch.size(); ++k)
                // Neighbours only: between others lies a turning point or the surface.
                if (branch[k].ray == branch[k - 1].ray + 1) fill(row, branch[k - 1], branch[k], false);
    // A ray that turns between two rows crosses the last one twice, and the
    // ray before it turns short of that row: between the two crossings lies
    // a sliver only rays between the two reach, which the fan does not hold.
    // It is filled from the two crossings, where nothing else reached, the
    // narrowest fold first: its ray is the nearest to the one that just grazes the row.
    struct Fold {
        const Crossing *a, *b;
    };
    std::vector<Fold> folds;
    for (const RayPath& r : fan)
        for (std::size_t k = 1; k < r.crossings.size(); ++k) {
            const Crossing &a = r.crossings[k - 1], &b = r.crossings[k];
            if (a.row == b.row && b.branch == a.branch + 1) folds.push_back({&a, &b});
        }
    std::stable_sort(folds.begin(), folds.end(), [](const Fold& p, const Fold& q) {
        return std::abs(p.b->x - p.a->x) < std::abs(q.b->x - q.a->x);
    });
    for (const Fold& f : folds) fill(f.a->row, *f.a, *f.b, true);
    return grid;
}

}  // namespace sonarsim::acoustics
