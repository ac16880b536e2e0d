#pragma once
// Reading the [container] table of a scene (scene.hpp ContainerSpec).
#include "scene/scene.hpp"
#include "scene/toml_reader.hpp"

namespace lbde::scene {

// After the domain, fluid, collision and DEM parts are read.
void read_container(TomlReader& r, Scene& sc);

}  // namespace lbde::scene
