// One sonar of the vehicle: its name, where it is mounted, its kind, the
// beam it renders and what else its kind needs.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <typeinfo>

#include "geometry/pose.hpp"
#include "sonar/fls_config.hpp"

namespace sonarsim::sonar {

class SonarKind;

// The first kind registered (sonar/sonar_kinds.cpp): a forward-looking sonar.
const SonarKind& defaultSonarKind();

// What a kind keeps besides the beam: an MSIS's scan, an SSS's tilt. A
// copyable box, so that a SonarSpec is a value like any other config.
class KindOptions {
public:
    KindOptions() = default;
    template <typename T>
    explicit KindOptions(T value) : held_(std::make_unique<Held<T>>(std::move(value))) {}
    KindOptions(const KindOptions& o) : held_(o.held_ ? o.held_->clone() : nullptr) {}
    KindOptions& operator=(const KindOptions& o) {
        held_ = o.held_ ? o.held_->clone() : nullptr;
        return *this;
    }
    KindOptions(KindOptions&&) noexcept = default;
    KindOptions& operator=(KindOptions&&) noexcept = default;

    // Throws std::logic_error when it holds no T: a spec built for another kind.
    template <typename T>
    T& as() {
        auto* held = dynamic_cast<Held<T>*>(held_.get());
        if (!held) throw std::logic_error(std::string("sonar spec: holds no ") + typeid(T).name());
        return held->value;
    }
    template <typename T>
    const T& as() const {
        return const_cast<KindOptions*>(this)->as<T>();
    }

private:
    struct Base {
        virtual ~Base() = default;
        virtual std::unique_ptr<Base> clone() const = 0;
    };
    template <typename T>
    struct Held final : Base {
        explicit Held(T v) : value(std::move(v)) {}
        std::unique_ptr<Base> clone() const override { return std::make_unique<Held>(value); }
        T value;
    };
    std::unique_ptr<Base> held_;
};

struct SonarSpec {
    std::string name = "fls";
    Pose mount;  // sonar (FLU) in the vehicle body (FLU); each kind says where its beams point from it
    // The beam the renderer sees: an FLS's fan; an MSIS's one beam; an SSS's
    // channel (each of two). Every field a kind shares with it (bins,
    // ranges, widths, output) lives here and only here.
    FlsConfig fls;
    const SonarKind* kind = &defaultSonarKind();
    KindOptions options;  // the kind's own fields (its folder's config type)

    // The fastest it pings, as its kind times it.
    double pingRate() const;
};

}  // namespace sonarsim::sonar
