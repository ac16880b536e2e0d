#pragma once
// Reading the discrete element part of a scene ([dem], [[particles]], dem.particles_csv,
// [[walls]]) and the coupling options ([coupling]).
#include <istream>
#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "scene/toml_reader.hpp"

namespace lbde::scene {

void read_dem(TomlReader& r, Scene& sc);
// The key a message about disk p names ("particles.3.<field>", or dem.particles_csv for a CSV row),
// and where it came from if that is a CSV row (" (file.csv:12)", or "").
std::string particle_key(const ParticleSpec& p, const char* field);
std::string particle_where(const ParticleSpec& p);
void read_coupling(TomlReader& r, Scene& sc);
// Particles from a CSV file; errors name the file and line. Shared by the scene reader.
std::vector<ParticleSpec> read_particles_csv(const std::string& path);
// The same from a stream; `path` names it in the messages.
std::vector<ParticleSpec> read_particles_csv(std::istream& in, const std::string& path);

}  // namespace lbde::scene
