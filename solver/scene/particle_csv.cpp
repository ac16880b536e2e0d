// Particle lists from CSV: a header naming the columns (x,y,radius required; density,vx,vy,omega,
// motion optional), then one disk per line. Every error names the file and the line.
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "scene/dem_scene.hpp"
#include "scene/scene_error.hpp"

namespace lbde::scene {
namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) {
    const auto b = cell.find_first_not_of(" \t\r"), e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

std::vector<ParticleSpec> read_particles_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SceneError(path + ": cannot open the particle CSV file");
  return read_particles_csv(in, path);
}

std::vector<ParticleSpec> read_particles_csv(std::istream& in, const std::string& path) {
  std::string line;
  int lineno = 0;
  auto fail = [&](const std::string& why) { throw SceneError(path + ":" + std::to_string(lineno) + ": " + why); };
  // Header (blank lines and lines starting with '#' are skipped everywhere).
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    header = split_csv(line);
    break;
  }
  if (header.empty()) fail("empty file: expected a header line with x,y,radius");
  static const std::vector<std::string> known{"x", "y", "radius", "density", "vx", "vy", "omega", "motion"};
  std::map<std::string, std::size_t> col;
  for (std::size_t c = 0; c < header.size(); ++c) {
    bool ok = false;
    for (const auto& k : known) ok = ok || k == header[c];
    if (!ok) fail("unknown column '" + header[c] + "' (known: x,y,radius,density,vx,vy,omega,motion)");
    if (col.count(header[c])) fail("column '" + header[c] + "' appears twice");
    col[header[c]] = c;
  }
  for (const char* need : {"x", "y", "radius"})
    if (!col.count(need)) fail(std::string("missing column '") + need + "'");
  std::vector<ParticleSpec> out;
  while (std::getline(in, line)) {
    ++lineno;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto cells = split_csv(line);
    if (cells.size() != header.size())
      fail("expected " + std::to_string(header.size()) + " values, got " + std::to_string(cells.size()));
    auto number = [&](const std::string& name) {
      const std::string& t = cells[col.at(name)];
      std::size_t used = 0;
      double v = 0;
      try {
        v = std::stod(t, &used);
      } catch (...) {
        used = 0;
      }
      if (t.empty() || used != t.size()) fail("column '" + name + "': '" + t + "' is not a number");
      if (!std::isfinite(v)) fail("column '" + name + "': must be finite (got " + t + ")");
      return v;
    };
    ParticleSpec p;
    p.origin = path + ":" + std::to_string(lineno);
    p.x = number("x");
    p.y = number("y");
    p.radius = number("radius");
    if (col.count("density")) p.density = number("density");
    if (col.count("vx")) p.velocity[0] = number("vx");
    if (col.count("vy")) p.velocity[1] = number("vy");
    if (col.count("omega")) p.omega = number("omega");
    if (col.count("motion")) {
      const std::string& word = cells[col.at("motion")];
      if (!parse_choice(word, p.motion)) fail("column 'motion': '" + word + "' is not one of free, fixed, imposed");
    }
    if (!(p.radius > 0)) fail("column 'radius': must be > 0");
    if (col.count("density") && !(p.density > 0)) fail("column 'density': must be > 0");
    out.push_back(p);
  }
  if (out.empty()) fail("no particle lines after the header");
  return out;
}

}  // namespace lbde::scene
