#include "sim/pressure_columns.hpp"

#include <algorithm>
#include <cmath>

namespace lbde::sim {

int pressure_column(double x, double h, int nx) {
  return std::clamp(static_cast<int>(std::floor(x / h)), 0, nx - 1);  // cell-centred nodes: cell [i h, (i+1) h)
}

PressureColumnReporter::PressureColumnReporter(const std::string& path, const std::vector<double>& stations,
                                               long long every, const Model& model, io::TimeSeriesCsv::Open mode)
    : when_(every), csv_(path, {"step", "time", "station", "x", "y", "p", "fluid"}, mode) {
  const auto& lat = model.fluid()->lattice();
  const double h = model.units()->h();
  for (double x : stations) columns_.push_back(pressure_column(x, h, lat.nx()));
}

void PressureColumnReporter::observe(const Model& model, bool last) {
  if (!when_.due(model.steps(), last)) return;
  const lb::Fluid& fluid = *model.fluid();
  const auto& uc = *model.units();
  const std::int32_t* solid_mask = model.solid_mask();
  const double h = uc.h();
  for (std::size_t k = 0; k < columns_.size(); ++k) {
    const int i = columns_[k];
    for (int j = 0; j < fluid.lattice().ny(); ++j) {
      const bool solid = solid_mask && solid_mask[std::size_t(i) + std::size_t(fluid.lattice().nx()) * j] >= 0;
      const double p = solid ? 0.0 : uc.pressure_to_si(fluid.node(i, j).rho);  // p = c_s^2 (rho - rho0), paper 2.2
      csv_.row({double(model.steps()), model.time(), double(k), (i + 0.5) * h, (j + 0.5) * h, p, solid ? 0.0 : 1.0});
    }
  }
}

void PressureColumnReporter::save_state(io::BinWriter& w) const {
  w.put(when_.done());
  w.put(csv_.bytes());
}

void PressureColumnReporter::load_state(io::BinReader& r) {
  when_.restore(r.get<long long>("a reporter cadence"));
  csv_.resume(r.get<std::uint64_t>("a file length"));
}

}  // namespace lbde::sim
