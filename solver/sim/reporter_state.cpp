// Checkpoint state of the reporters: cadences, rows written, file lengths; a resumed run's files
// are cut back to their length at the checkpoint, and snapshots written after it are removed.
#include <cstdlib>
#include <filesystem>

#include "sim/reporters.hpp"

namespace lbde::sim {
namespace {

void save_pvd(io::BinWriter& w, const io::PvdSeries& pvd) {
  w.put(std::uint64_t(pvd.entries().size()));
  for (const auto& [t, name] : pvd.entries()) {
    w.put(t);
    w.str(name);
  }
}

// Removes the snapshots `stem_<step>.ext` of `dir` after step `done` (written after the checkpoint).
void remove_snapshots_after(const std::string& dir, const std::string& stem, const std::string& ext, long long done) {
  std::error_code ec;
  for (const auto& f : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = f.path().filename().string();
    const std::size_t digits = 9;
    if (name.size() != stem.size() + 1 + digits + 1 + ext.size() || name.rfind(stem + "_", 0) != 0 ||
        name.substr(name.size() - ext.size() - 1) != "." + ext)
      continue;
    const std::string num = name.substr(stem.size() + 1, digits);
    if (num.find_first_not_of("0123456789") != std::string::npos) continue;
    if (std::atoll(num.c_str()) > done) std::filesystem::remove(f.path(), ec);
  }
}

void load_snapshot_series(io::BinReader& r, Cadence& when, io::PvdSeries& pvd, const std::string& dir,
                          const char* stem, const char* ext) {
  when.restore(r.get<long long>("a reporter cadence"));
  const auto n = r.get<std::uint64_t>("a snapshot list");
  io::PvdSeries::Entries e;
  for (std::uint64_t k = 0; k < n; ++k) {
    const double t = r.get<double>("a snapshot list");
    e.emplace_back(t, r.str("a snapshot list"));
  }
  remove_snapshots_after(dir, stem, ext, when.done());
  pvd.restore(std::move(e));
}

// A CSV series: the reporter's counter (last step written, or rows written) and the file length.
void save_series(io::BinWriter& w, long long counter, const io::TimeSeriesCsv& csv) {
  w.put(counter);
  w.put(csv.bytes());
}
long long load_series(io::BinReader& r, io::TimeSeriesCsv& csv) {
  const auto counter = r.get<long long>("a reporter counter");
  csv.resume(r.get<std::uint64_t>("a file length"));
  return counter;
}

}  // namespace

void FluidSeriesReporter::save_state(io::BinWriter& w) const {
  w.put(when_.done());
  save_pvd(w, pvd_);
}
void FluidSeriesReporter::load_state(io::BinReader& r) { load_snapshot_series(r, when_, pvd_, dir_, "fields", "vti"); }

void ParticleSeriesReporter::save_state(io::BinWriter& w) const {
  w.put(when_.done());
  save_pvd(w, pvd_);
}
void ParticleSeriesReporter::load_state(io::BinReader& r) {
  load_snapshot_series(r, when_, pvd_, dir_, "particles", "vtp");
}

void TimeSeriesReporter::save_state(io::BinWriter& w) const { save_series(w, when_.done(), *csv_); }
void TimeSeriesReporter::load_state(io::BinReader& r) { when_.restore(load_series(r, *csv_)); }
void ParticleSeriesCsvReporter::save_state(io::BinWriter& w) const { save_series(w, when_.done(), csv_); }
void ParticleSeriesCsvReporter::load_state(io::BinReader& r) { when_.restore(load_series(r, csv_)); }
void ContactReporter::save_state(io::BinWriter& w) const { save_series(w, when_.done(), csv_); }
void ContactReporter::load_state(io::BinReader& r) { when_.restore(load_series(r, csv_)); }
void HydroForceReporter::save_state(io::BinWriter& w) const { save_series(w, when_.done(), csv_); }
void HydroForceReporter::load_state(io::BinReader& r) { when_.restore(load_series(r, csv_)); }
void ContainerReporter::save_state(io::BinWriter& w) const { save_series(w, when_.done(), csv_); }
void ContainerReporter::load_state(io::BinReader& r) { when_.restore(load_series(r, csv_)); }
// Event logs: the count stands where the cadence does.
void RemovalReporter::save_state(io::BinWriter& w) const { save_series(w, (long long)written_, csv_); }
void RemovalReporter::load_state(io::BinReader& r) { written_ = std::size_t(load_series(r, csv_)); }
void BondBreakReporter::save_state(io::BinWriter& w) const { save_series(w, (long long)written_, csv_); }
void BondBreakReporter::load_state(io::BinReader& r) { written_ = std::size_t(load_series(r, csv_)); }

}  // namespace lbde::sim
