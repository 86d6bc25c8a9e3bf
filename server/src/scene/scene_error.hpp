#pragma once

#include <stdexcept>

namespace sonarsim::scene {

// A scene that cannot be loaded; the text names the file and element at fault.
class SceneError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace sonarsim::scene
