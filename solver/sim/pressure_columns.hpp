#pragma once
// pressure_columns.csv: the pressure profile over y of chosen lattice columns (stations x = const),
// for measured pressure drops between two cross-sections of a flow (e.g. across a porous sample).
#include <vector>

#include "sim/reporters.hpp"

namespace lbde::sim {

// One row per node of each station's column, every `every` steps (and the first and last state):
//   step, time [s], station (index into the given x list), x [m] and y [m] of the node (cell
//   centre), p [Pa] (gauge, p = c_s^2 (rho - rho0)), fluid (1: fluid node, 0: covered by a disk;
//   its p is then 0 and means nothing).
// A station x selects the column of nodes whose cell [i h, (i+1) h) holds it (x = lx: the last).
class PressureColumnReporter final : public Reporter {
 public:
  PressureColumnReporter(const std::string& path, const std::vector<double>& stations, long long every,
                         const Model& model, io::TimeSeriesCsv::Open mode);
  void observe(const Model& model, bool last) override;
  void save_state(io::BinWriter& w) const override;
  void load_state(io::BinReader& r) override;
  const std::vector<int>& columns() const { return columns_; }

 private:
  std::vector<int> columns_;
  Cadence when_;
  io::TimeSeriesCsv csv_;
};

// The lattice column holding station x [m] of a lattice with nx nodes of step h.
int pressure_column(double x, double h, int nx);

}  // namespace lbde::sim
