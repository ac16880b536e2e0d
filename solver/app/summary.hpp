#pragma once
// summary.json: the resolved scene, the derived parameters, the run's figures and its status.
#include <string>

#include <nlohmann/json.hpp>

#include "sim/fluid_setup.hpp"
#include "sim/model.hpp"
#include "sim/threads.hpp"
#include "sim/run_loop.hpp"

namespace lbde::app {

nlohmann::json lattice_json(const sim::LatticeParams& p);
// `threads`: the run's thread setting (sim/threads.hpp), stated with where it came from.
nlohmann::json summary_json(const sim::Model& model, const std::string& status, const sim::ThreadSetting& threads);
// Coupled runs: the fastest disk surface speed in units of C and the first step above the limit.
void add_disk_speed(nlohmann::json& j, const sim::RunResult& r, const sim::Model& model);
void add_result(nlohmann::json& j, const sim::RunResult& r, const sim::Model& model);
void write_summary(const std::string& dir, const nlohmann::json& j);

}  // namespace lbde::app
