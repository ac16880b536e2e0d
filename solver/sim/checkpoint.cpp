#include "sim/checkpoint.hpp"

#include <cinttypes>
#include <cstdio>
#include <sstream>

#include "io/binary_io.hpp"
#include "io/checkpoint_file.hpp"

namespace lbde::sim {
namespace {

// "/dem/particles/3/radius" -> "dem.particles.3.radius"
std::string dotted(const std::string& pointer) {
  std::string k = pointer.empty() ? pointer : pointer.substr(1);
  for (char& c : k)
    if (c == '/') c = '.';
  return k;
}

std::string value_at(const nlohmann::json& j, const std::string& pointer) {
  const nlohmann::json::json_pointer p(pointer);
  return j.contains(p) ? j.at(p).dump() : "(not set)";
}

void check_scene(const std::string& stored, const std::string& current) {
  if (stored == current) return;
  nlohmann::json a, b;
  try {
    a = nlohmann::json::parse(stored);
    b = nlohmann::json::parse(current);
  } catch (const nlohmann::json::exception&) {
    throw CheckpointError("", "the checkpoint's scene record is unreadable");
  }
  const nlohmann::json patch = nlohmann::json::diff(a, b);
  std::string key, reason = "the checkpoint was written for another scene";
  if (!patch.empty()) {
    const std::string ptr = patch[0].value("path", "");
    key = dotted(ptr);
    reason += " (checkpoint " + value_at(a, ptr) + ", scene " + value_at(b, ptr) + ")";
  }
  throw CheckpointError(key, reason + "; resume with the scene it was written for, or run without --resume");
}

}  // namespace

std::string scene_fingerprint(const scene::Scene& sc) {
  nlohmann::json j = sc.resolved;
  if (j.contains("output") && j["output"].is_object()) {
    j["output"].erase("checkpoint_every");
    j["output"].erase("checkpoint_minutes");
  }
  if (j.contains("run") && j["run"].is_object()) j["run"].erase("threads");
  std::ostringstream parts;
  parts.precision(17);
  for (const auto& p : sc.dem.particles)
    parts << p.x << ',' << p.y << ',' << p.radius << ',' << p.density << ',' << p.velocity[0] << ','
          << p.velocity[1] << ',' << p.omega << ',' << scene::name(p.motion) << ';';
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016" PRIx64, io::fnv1a64(parts.str()));
  j["particles_checksum"] = hex;
  return j.dump();
}

void write_checkpoint(const std::string& path, const std::string& fingerprint, const Model& model,
                      const Reporters& reporters, const LoopState& state) {
  std::ostringstream out(std::ios::binary);
  io::BinWriter w(out);
  w.str(fingerprint);
  model.save_state(out);
  state.save_state(w);
  w.put(std::uint64_t(reporters.size()));
  for (const auto& r : reporters) {
    std::ostringstream one(std::ios::binary);
    io::BinWriter rw(one);
    r->save_state(rw);
    w.str(one.str());
  }
  io::write_checkpoint_file(path, out.str());
}

void read_checkpoint(const std::string& path, const std::string& fingerprint, Model& model,
                     const Reporters& reporters, LoopState& state) {
  std::string payload;
  try {
    payload = io::read_checkpoint_file(path);
  } catch (const std::runtime_error& e) {
    throw CheckpointError("", e.what());
  }
  std::istringstream in(payload, std::ios::binary);
  io::BinReader r(in);
  try {
    check_scene(r.str("the scene record"), fingerprint);
    model.load_state(in);
    state.load_state(r);
    if (r.get<std::uint64_t>("the reporter count") != reporters.size())
      throw std::runtime_error("the checkpoint has another set of outputs");
    std::vector<std::string> blobs;
    for (std::size_t k = 0; k < reporters.size(); ++k) blobs.push_back(r.str("a reporter state"));
    for (std::size_t k = 0; k < reporters.size(); ++k) {
      std::istringstream one(blobs[k], std::ios::binary);
      io::BinReader rr(one);
      reporters[k]->load_state(rr);
    }
  } catch (const CheckpointError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw CheckpointError("", std::string("cannot resume from it: ") + e.what());
  }
}

}  // namespace lbde::sim
