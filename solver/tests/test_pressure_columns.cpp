// pressure_columns.csv (output.pressure_columns): the column a station selects, the pressure profile
// of a known initial field, the fluid flag under a disk, the rows' cadence, and bad keys refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "scene/scene_error.hpp"
#include "sim/model.hpp"
#include "sim/pressure_columns.hpp"

namespace {

using namespace lbde;

// A 4 mm x 2 mm pressure-driven channel, h = 1e-4 m (40 x 20 nodes), started from the linear drop
// p(x) = 0.5 - 125 x [Pa], with one fixed disk of radius 3e-4 m centred at (2e-3, 1e-3).
const char* kChannel = R"(
[domain]
lx = 4.0e-3
ly = 2.0e-3
h = 1.0e-4
[fluid]
nu = 1.0e-6
pressure = 0.5
pressure_gradient = [-125.0, 0.0]
[collision]
lambda = 0.8
[boundary.left]
type = "pressure"
pressure = 0.5
[boundary.right]
type = "pressure"
pressure = 0.0
[boundary.bottom]
type = "wall"
[boundary.top]
type = "wall"
[dem]
density = 1500.0
kn_over_d = 1.0e5
[[particles]]
x = 2.0e-3
y = 1.0e-3
radius = 3.0e-4
motion = "fixed"
[run]
steps = 6
[output]
monitor_every = 2
)";

std::vector<std::vector<double>> read_rows(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "step,time,station,x,y,p,fluid");
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) r.push_back(std::stod(cell));
    rows.push_back(r);
  }
  return rows;
}

std::string error_of(const std::vector<std::string>& sets) {
  try {
    scene::load_scene_text(kChannel, "channel.toml", sets);
  } catch (const scene::SceneError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(PressureColumns, StationSelectsTheCellHoldingIt) {
  EXPECT_EQ(sim::pressure_column(0.0, 1e-4, 40), 0);
  EXPECT_EQ(sim::pressure_column(0.99e-4, 1e-4, 40), 0);
  EXPECT_EQ(sim::pressure_column(1.01e-4, 1e-4, 40), 1);
  EXPECT_EQ(sim::pressure_column(4.0e-3, 1e-4, 40), 39);  // x = lx: the last column
}

TEST(PressureColumns, ProfileOfTheInitialDropAndTheDiskCovered) {
  const scene::Scene sc = scene::load_scene_text(
      kChannel, "channel.toml", {"output.pressure_columns=[1.05e-3, 2.0e-3]", "output.pressure_columns_every=4"});
  ASSERT_EQ(sc.output.pressure_columns.size(), 2u);
  EXPECT_EQ(sc.output.pressure_columns_every, 4);
  sim::Model model(sc);
  const std::string path = (std::filesystem::temp_directory_path() / "lbde_pressure_columns.csv").string();
  {
    sim::PressureColumnReporter rep(path, sc.output.pressure_columns, sc.output.pressure_columns_every, model,
                                    io::TimeSeriesCsv::Open::fresh);
    EXPECT_EQ(rep.columns(), (std::vector<int>{10, 20}));
    rep.observe(model, false);  // step 0
    for (int s = 1; s <= 6; ++s) {
      model.step();
      rep.observe(model, s == 6);  // rows at steps 0, 4 and the last, 6
    }
  }
  const auto rows = read_rows(path);
  ASSERT_EQ(rows.size(), 3u * 2u * 20u);
  EXPECT_EQ(rows[0][0], 0.0);
  EXPECT_EQ(rows[40][0], 4.0);
  EXPECT_EQ(rows[80][0], 6.0);
  int covered = 0;
  for (int k = 0; k < 40; ++k) {  // step 0: the initial linear drop at the node's x, p = 0.5 - 125 x
    const auto& r = rows[std::size_t(k)];
    const int station = k / 20;
    EXPECT_EQ(r[2], double(station));
    EXPECT_NEAR(r[3], station == 0 ? 1.05e-3 : 2.05e-3, 1e-12);
    EXPECT_NEAR(r[4], (k % 20 + 0.5) * 1e-4, 1e-12);
    if (r[6] == 1.0) {
      EXPECT_NEAR(r[5], 0.5 - 125.0 * r[3], 1e-9) << "row " << k;
    } else {
      ++covered;
      EXPECT_EQ(r[5], 0.0);
    }
    if (station == 0) EXPECT_EQ(r[6], 1.0) << "no disk at x = 1.05 mm";
  }
  // the disk (r = 3e-4 m) covers the nodes of column 20 (x = 2.05 mm) with |y - 1 mm| < sqrt(r^2 - 0.05^2 mm^2)
  EXPECT_EQ(covered, 6);
}

TEST(PressureColumns, BadValuesAreRefusedWithFileKeyAndReason) {
  EXPECT_EQ(error_of({"output.pressure_columns=[1e-3]"}), "no error");
  const std::string out = error_of({"output.pressure_columns=[1e-3, 5e-3]"});
  EXPECT_EQ(out.rfind("channel.toml: key 'output.pressure_columns'", 0), 0u) << out;
  EXPECT_NE(out.find("outside the domain"), std::string::npos) << out;
  EXPECT_NE(error_of({"output.pressure_columns=[1e-3, \"a\"]"}).find("not a number"), std::string::npos);
  EXPECT_NE(error_of({"output.pressure_columns=1e-3"}).find("expected an array of numbers"), std::string::npos);
  EXPECT_NE(error_of({"output.pressure_columns_every=-1"}).find("key 'output.pressure_columns_every': must be >= 0"),
            std::string::npos);
}

TEST(PressureColumns, ResumedFromAStateEqualsTheUninterruptedFile) {
  const scene::Scene sc =
      scene::load_scene_text(kChannel, "channel.toml", {"output.pressure_columns=[1.05e-3, 2.0e-3]"});
  const auto dir = std::filesystem::temp_directory_path();
  const std::string whole = (dir / "lbde_pc_whole.csv").string(), cut = (dir / "lbde_pc_cut.csv").string();
  auto slurp = [](const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  {
    sim::Model model(sc);
    sim::PressureColumnReporter rep(whole, sc.output.pressure_columns, 2, model, io::TimeSeriesCsv::Open::fresh);
    rep.observe(model, false);
    for (int s = 1; s <= 6; ++s) model.step(), rep.observe(model, s == 6);
  }
  std::stringstream state(std::ios::in | std::ios::out | std::ios::binary), model_state(std::ios::in | std::ios::out | std::ios::binary);
  {
    sim::Model model(sc);
    sim::PressureColumnReporter rep(cut, sc.output.pressure_columns, 2, model, io::TimeSeriesCsv::Open::fresh);
    rep.observe(model, false);
    for (int s = 1; s <= 3; ++s) model.step(), rep.observe(model, false);
    io::BinWriter w(state);
    rep.save_state(w);
    model.save_state(model_state);
    for (int s = 4; s <= 5; ++s) model.step(), rep.observe(model, false);  // written after the checkpoint: cut away
  }
  sim::Model model(sc);
  model.load_state(model_state);
  sim::PressureColumnReporter rep(cut, sc.output.pressure_columns, 2, model, io::TimeSeriesCsv::Open::resume);
  io::BinReader r(state);
  rep.load_state(r);
  for (int s = 4; s <= 6; ++s) model.step(), rep.observe(model, s == 6);
  EXPECT_EQ(slurp(cut), slurp(whole));
}
