#pragma once
// Reporters observe the run at chosen steps and write its outputs; the run loop knows none of them
// by name. Each one is small and independent.
#include <memory>
#include <string>
#include <vector>

#include "io/binary_io.hpp"
#include "io/csv_writer.hpp"
#include "io/particle_snapshot.hpp"
#include "io/vtk_writer.hpp"
#include "sim/model.hpp"

namespace lbde::sim {

// Global fluid quantities of one state, physical units per unit depth.
struct Monitors {
  double mass = 0, momentum_x = 0, momentum_y = 0, kinetic_energy = 0, max_velocity = 0, max_mach = 0;
  bool finite = true;
};
// Over the fluid nodes (solid nodes of a coupled model excluded).
Monitors monitors(const Model& model);
io::ParticleSnapshot particle_snapshot(const Model& model);

class Reporter {
 public:
  virtual ~Reporter() = default;
  // Called at the start and after every step; `last` is true for the final state of the run.
  virtual void observe(const Model& model, bool last) = 0;
  // What the reporter keeps between steps (cadence, rows written, file lengths), for a checkpoint.
  // load_state (a resumed run) also cuts its files back to their length at the checkpoint.
  virtual void save_state(io::BinWriter& w) const = 0;
  virtual void load_state(io::BinReader& r) = 0;
};

// Does the reporter write at this step? (start, every `every` steps, and the last state)
class Cadence {
 public:
  explicit Cadence(long long every) : every_(every) {}
  bool due(long long step, bool last) {
    const bool d = (step == 0 || (every_ > 0 && step % every_ == 0) || last) && step != done_;
    if (d) done_ = step;
    return d;
  }
  long long done() const { return done_; }
  void restore(long long done) { done_ = done; }

 private:
  long long every_, done_ = -1;
};

class FluidSeriesReporter final : public Reporter {
 public:
  FluidSeriesReporter(const std::string& dir, long long every) : dir_(dir), when_(every), pvd_(dir + "/fields.pvd") {}
  void observe(const Model& model, bool last) override;
  void save_state(io::BinWriter& w) const override;
  void load_state(io::BinReader& r) override;

 private:
  std::string dir_;
  Cadence when_;
  io::PvdSeries pvd_;
};

// fields_<step>.csv snapshots of the fluid.
class FluidCsvReporter final : public Reporter {
 public:
  FluidCsvReporter(const std::string& dir, long long every) : dir_(dir), when_(every) {}
  void observe(const Model& model, bool last) override;
  void save_state(io::BinWriter& w) const override { w.put(when_.done()); }
  void load_state(io::BinReader& r) override { when_.restore(r.get<long long>("a reporter cadence")); }

 private:
  std::string dir_;
  Cadence when_;
};

class ParticleSeriesReporter final : public Reporter {
 public:
  ParticleSeriesReporter(const std::string& dir, long long every)
      : dir_(dir), when_(every), pvd_(dir + "/particles.pvd") {}
  void observe(const Model& model, bool last) override;
  void save_state(io::BinWriter& w) const override;
  void load_state(io::BinReader& r) override;

 private:
  std::string dir_;
  Cadence when_;
  io::PvdSeries pvd_;
};

// timeseries.csv: fluid monitors and/or DEM energies, bonds and contacts.
class TimeSeriesReporter final : public Reporter {
 public:
  TimeSeriesReporter(const std::string& path, long long every, const Model& model, io::TimeSeriesCsv::Open mode);
  void observe(const Model& model, bool last) override;
  void save_state(io::BinWriter& w) const override;
  void load_state(io::BinReader& r) override;

 private:
  Cadence when_;
  std::unique_ptr<io::TimeSeriesCsv> csv_;
};

// particles_series.csv: the state of every disk, in long format.
class ParticleSeriesCsvReporter final : public Reporter {
 public:
  ParticleSeriesCsvReporter(const std::string& path, long long every, io::TimeSeriesCsv::Open mode);
  void observe(const Model& model, bool last) override;
  void save_state(io::BinWriter& w) const override;
  void load_state(io::BinReader& r) override;

 private:
  Cadence when_;
  io::TimeSeriesCsv csv_;
};

// contacts.csv: every interaction (overlapping or bonded) at the chosen steps.
class ContactReporter final : public Reporter {
 public:
  ContactReporter(const std::string& path, long long every, io::TimeSeriesCsv::Open mode);
  void observe(const Model& model, bool last) override;
  void save_state(io::BinWriter& w) const override;
  void load_state(io::BinReader& r) override;

 private:
  Cadence when_;
  io::TimeSeriesCsv csv_;
};

// removed.csv: one row per disk taken out by a sink.
class RemovalReporter final : public Reporter {
 public:
  RemovalReporter(const std::string& path, io::TimeSeriesCsv::Open mode);
  void observe(const Model& model, bool last) override;
  void save_state(io::BinWriter& w) const override;
  void load_state(io::BinReader& r) override;

 private:
  io::TimeSeriesCsv csv_;
  std::size_t written_ = 0;
};

// bond_breaks.csv: one row per bond failure (disk, other disk or wall, tensile or shear).
class BondBreakReporter final : public Reporter {
 public:
  BondBreakReporter(const std::string& path, io::TimeSeriesCsv::Open mode);
  void observe(const Model& model, bool last) override;
  void save_state(io::BinWriter& w) const override;
  void load_state(io::BinReader& r) override;

 private:
  io::TimeSeriesCsv csv_;
  std::size_t written_ = 0;
};

// hydro_forces.csv: per-disk hydrodynamic force and torque, before and after the two-step average.
class HydroForceReporter final : public Reporter {
 public:
  HydroForceReporter(const std::string& path, long long every, io::TimeSeriesCsv::Open mode);
  void observe(const Model& model, bool last) override;
  void save_state(io::BinWriter& w) const override;
  void load_state(io::BinReader& r) override;

 private:
  Cadence when_;
  io::TimeSeriesCsv csv_;
};

// container.csv: force and torque per unit depth on the circular container's wall (scene [container]).
class ContainerReporter final : public Reporter {
 public:
  ContainerReporter(const std::string& path, long long every, io::TimeSeriesCsv::Open mode);
  void observe(const Model& model, bool last) override;
  void save_state(io::BinWriter& w) const override;
  void load_state(io::BinReader& r) override;

 private:
  Cadence when_;
  io::TimeSeriesCsv csv_;
};

}  // namespace lbde::sim
