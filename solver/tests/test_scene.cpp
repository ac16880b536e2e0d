// Scene files: the key reference page matches the registry, and the reader rejects bad input with
// the key named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "scene/key_registry.hpp"
#include "scene/scene.hpp"
#include "scene/scene_error.hpp"

using namespace lbde::scene;

namespace {
std::string write_tmp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

const char* kGood = R"(
[domain]
lx = 1e-3
ly = 5e-4
ny = 10
[fluid]
nu = 1e-6
[collision]
lambda = 0.9
[boundary.left]
type = "periodic"
[boundary.right]
type = "periodic"
[boundary.bottom]
type = "wall"
[boundary.top]
type = "moving_wall"
velocity = [0.01, 0.0]
[run]
steps = 10
)";
}  // namespace

TEST(SceneKeys, ReferencePageIsUpToDate) {
  std::ifstream in(std::string(LBDE_SOURCE_DIR) + "/solver/scene/SCENE_KEYS.md");
  ASSERT_TRUE(in) << "solver/scene/SCENE_KEYS.md missing; regenerate with `lbde keys`";
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), keys_markdown()) << "regenerate: build/release/solver/lbde keys > solver/scene/SCENE_KEYS.md";
}

TEST(Scene, ReadsAGoodSceneWithDefaults) {
  const Scene sc = load_scene(write_tmp("lbde_good.toml", kGood));
  EXPECT_EQ(sc.domain.nx, 20);
  EXPECT_DOUBLE_EQ(sc.domain.h, 5e-5);
  EXPECT_DOUBLE_EQ(sc.fluid.rho0, 1000.0);
  EXPECT_EQ(sc.sides[3].type, SideType::moving_wall);
  EXPECT_DOUBLE_EQ(sc.resolved["fluid"]["rho0"].get<double>(), 1000.0);
  EXPECT_EQ(sc.resolved["output"]["monitor_every"].get<long long>(), 100);
}

TEST(Scene, OverridesReachAnyKey) {
  const Scene sc = load_scene(write_tmp("lbde_good2.toml", kGood),
                              {"collision.lambda=0.75", "collision.model=trt", "boundary.top.velocity=[0.02, 0]",
                               "output.vtk=false"});
  EXPECT_DOUBLE_EQ(sc.collision.lambda, 0.75);
  EXPECT_EQ(sc.collision.model, CollisionModel::trt);
  EXPECT_DOUBLE_EQ(sc.sides[3].velocity[0], 0.02);
  EXPECT_FALSE(sc.output.vtk);
}

TEST(Scene, ErrorsNameFileKeyAndReason) {
  const std::string f = write_tmp("lbde_bad.toml", kGood);
  auto message = [&](std::vector<std::string> o) {
    try {
      load_scene(f, o);
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({"collision.lambda=0.5"}).find("key 'collision.lambda': must be > 1/2"), std::string::npos);
  EXPECT_NE(message({"fluid.nuu=1"}).find("key 'fluid.nuu': unknown key"), std::string::npos);
  EXPECT_NE(message({"boundary.bottom.pressure=1"}).find("key 'boundary.bottom.pressure': not used"), std::string::npos);
  EXPECT_NE(message({"fluid.nu=\"x\""}).find("expected a number"), std::string::npos);
  EXPECT_NE(message({"boundary.left.type=wall"}).find("periodic needs the opposite side"), std::string::npos);
  EXPECT_NE(message({"domain.h=1e-5"}).find("exactly one of"), std::string::npos);
  EXPECT_EQ(message({}), "no error");
  EXPECT_EQ(message({"collision.lambda=0.5"}).rfind(f + ": key", 0), 0u);  // starts with the file
}
