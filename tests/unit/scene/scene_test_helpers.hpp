#pragma once
// Helpers shared by the scene tests: the InputError of a scene that must be refused.
#include <gtest/gtest.h>

#include <string>

#include "solver/common/error.hpp"
#include "solver/scene/scene_parser.hpp"

namespace rwmi::scene::testing {

// The InputError of building `scene`, which must fail (a test failure if it is accepted).
inline InputError error_of(const nlohmann::json& scene) {
  try {
    build_scene(scene, ".");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "scene was accepted: " << scene.dump();
  return InputError("", "", "");
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace rwmi::scene::testing
