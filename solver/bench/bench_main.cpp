// lbde_bench: the performance benchmark, in one process and one run (Google Benchmark drives the
// timing loops; this file registers them and writes one JSON file with every repetition).
//
//   lbde_bench [--smoke] [--json FILE] [--max-threads N] [--stream-mib MIB] [--benchmark_...]
//
// Groups (name = group/param:value/...):
//   stream_copy   STREAM-style copy, ordinary and non-temporal stores, 1 and 2 threads; one pass
//                 before everything else and one after
//   periodic      LB step on a doubly periodic 2048^2 lattice: BGK and TRT, ordinary, streaming and
//                 automatic stores, 1 and 2 threads (double precision)
//   size_sweep    BGK step against the lattice size (cache-resident to memory-bound)
//   isa           BGK and TRT step, the build's instruction set against the run-time choice
//   scene         whole steps of the channel, disk-drag and HET-like scenes
//   scene_split   the same scenes, each part of the step timed from outside (bench/scenes.hpp)
//   dem           DE steps of dense bonded packings of 1e3, 1e4 and 1e5 disks
// Before the timings it checks that the LB state after N steps is bitwise identical with 1 and 2
// threads (and with ordinary and streaming stores). Timings are measured, never judged: the exit
// status is 0 whenever the run completed and the JSON was written (1 if a determinism check failed).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <unistd.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "bench/machine.hpp"
#include "bench/scenes.hpp"
#include "bench/stream_copy.hpp"
#include "lb/collide_stream.hpp"

namespace {

using json = nlohmann::ordered_json;
using lbde::lb::KernelIsa;
using lbde::lb::StoreMode;
namespace bench = lbde::bench;
namespace lb = lbde::lb;

// A scene file timed as `lbde run` assembles it (--scene NAME=FILE, --scene-set NAME=key=value).
struct UserScene {
  std::string name, file;
  std::vector<std::string> overrides;
  double cells = 0;  // lattice nodes, read when registered
};

struct Settings {
  std::vector<UserScene> scenes;
  bool smoke = false;
  std::string json_path = "lbde_bench.json";
  int max_threads = 2;
  double stream_mib = 0;  // per array; 0: four times the last-level cache (at least 256 MiB)
};

void set_threads(int t) {
#ifdef _OPENMP
  omp_set_num_threads(t);
#else
  (void)t;
#endif
}

double load1() { return bench::load_average()[0]; }

std::string now_iso() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

// How a lattice benchmark stores and streams: in place (AA pattern), two lattices with ordinary or
// with streaming stores, or what a solver run chooses (automatic: in place where the boundaries
// allow it, else two lattices with automatic stores).
struct Scheme {
  const char* name;
  lb::Storage storage;
  StoreMode store;
};
constexpr Scheme kInPlace{"in_place", lb::Storage::in_place, StoreMode::automatic};
constexpr Scheme kOrdinary{"ordinary", lb::Storage::two_lattice, StoreMode::ordinary};
constexpr Scheme kStreaming{"streaming", lb::Storage::two_lattice, StoreMode::streaming};
constexpr Scheme kAutomatic{"automatic", lb::Storage::automatic, StoreMode::automatic};

// ---- registry and results -------------------------------------------------------------------

struct Entry {
  std::string name, group;
  json params;
};
std::vector<Entry> g_entries;
std::map<std::string, json> g_runs;  // name -> repetitions

// Many short repetitions of a fixed number of iterations: on a shared machine the shortest
// repetition is the one least disturbed, and short ones are more often undisturbed.
struct Timing {
  int reps = 1;
  long iterations = 1;
};

// Iterations that make a repetition about `seconds` long at `rate` items per second.
long iterations_for(double items, double rate, double seconds) {
  return std::max(1L, long(seconds * rate / items));
}

void add(const std::string& group, const json& params, const Timing& t, std::function<void(benchmark::State&)> fn) {
  std::string name = group;
  for (const auto& [k, v] : params.items()) name += "/" + k + ":" + (v.is_string() ? v.get<std::string>() : v.dump());
  g_entries.push_back({name, group, params});
  auto* b = benchmark::RegisterBenchmark(name.c_str(), [fn](benchmark::State& st) { fn(st); });
  // Wall time decides; the process CPU time (all threads) shows how much of it the process ran.
  b->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond)->Repetitions(t.reps);
  b->Iterations(t.iterations);
}

// Console output as usual; every repetition is also kept for the JSON file.
class Collector : public benchmark::ConsoleReporter {
 public:
  // Colour and tables on a terminal; plain name=value counters in logs.
  Collector() : ConsoleReporter(isatty(STDOUT_FILENO) ? OO_ColorTabular : OO_None) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration) continue;
      json rep;
      rep["iterations"] = r.iterations;
      rep["seconds_per_iteration"] = r.iterations ? r.real_accumulated_time / double(r.iterations) : 0.0;
      // CPU time of the whole process (every thread): below threads x wall time when descheduled.
      rep["cpu_seconds_per_iteration"] = r.iterations ? r.cpu_accumulated_time / double(r.iterations) : 0.0;
      if (r.error_occurred) rep["error"] = r.error_message;
      json c = json::object();
      for (const auto& [k, v] : r.counters) c[k] = v.value;
      rep["counters"] = c;
      g_runs[r.run_name.function_name].push_back(rep);
    }
  }
};

// One cached object at a time (copy arrays, a lattice, an engine), reused across repetitions and
// thread counts, released when a benchmark needs another (lattices of 1 GB do not pile up).
class Cache {
 public:
  template <class T, class Make>
  T& get(const std::string& key, Make make) {
    if (key != key_ || !obj_) {
      obj_.reset();
      key_.clear();
      std::unique_ptr<T> p = make();
      obj_ = std::shared_ptr<void>(p.release(), [](void* q) { delete static_cast<T*>(q); });
      key_ = key;
    }
    return *static_cast<T*>(obj_.get());
  }
  void clear() {
    obj_.reset();
    key_.clear();
  }

 private:
  std::string key_;
  std::shared_ptr<void> obj_;
};
Cache g_cache;

struct SceneAndSplit {
  std::unique_ptr<bench::Scene> scene;
  std::unique_ptr<bench::SplitStepper> split;
};

struct Packing {
  std::unique_ptr<lbde::dem::Engine> engine;
  double dt = 0;
};

// ---- the benchmarks -------------------------------------------------------------------------

std::vector<int> thread_counts(const Settings& s) {
  std::vector<int> t{1};
  if (s.max_threads >= 2) t.push_back(2);
  return t;
}

// Registered twice, before and after everything else (pass "first" / "last"): the machine's
// bandwidth is the best over both, so that a busy spell of the shared machine during one pass does
// not set the roofline.
void register_stream(const Settings& s, const char* pass) {
  std::size_t bytes = std::size_t(s.stream_mib * double(1 << 20));
  if (bytes == 0) bytes = s.smoke ? std::size_t(16) << 20 : std::max(std::size_t(256) << 20, 4 * bench::last_level_cache_bytes());
  const std::size_t count = bytes / sizeof(double);
  const int init_threads = s.max_threads;
  const Timing t = s.smoke ? Timing{1, 2} : Timing{10, 1};
  for (const bool nt : {false, true})
    for (const int th : thread_counts(s))
      add("stream_copy", {{"store", nt ? "streaming" : "ordinary"}, {"threads", th}, {"pass", pass}}, t,
          [=](benchmark::State& st) {
            auto& a = g_cache.get<bench::CopyArrays>("stream", [&] { return std::make_unique<bench::CopyArrays>(count, init_threads); });
            for (auto _ : st) a.copy(th, nt);
            benchmark::DoNotOptimize(a.checksum());
            st.counters["bytes"] = 16.0 * double(a.count());  // STREAM's count: one read and one write
            st.counters["array_bytes"] = 8.0 * double(a.count());
            st.counters["load1"] = load1();
          });
}

// Repetitions of about 30 ms (at 100 MLUPS), at least one step.
Timing lattice_timing(const Settings& s, double cells, int reps) {
  return s.smoke ? Timing{1, iterations_for(cells, 1e8, 0.003)} : Timing{reps, iterations_for(cells, 1e8, 0.03)};
}

// Traffic model of one step of the scene's sweep (in place or two lattices), with the density
// field the coupled scenes keep for the disk links (Fluid::keep_density: one more double written
// per node, its lines read for ownership first).
lb::SweepTraffic traffic_of(const lb::Fluid& f) {
  const auto& lat = f.lattice();
  lb::SweepTraffic t = f.in_place() ? lb::sweep_traffic_in_place(lat) : lb::sweep_traffic(lat, f.sweep().streaming(lat));
  if (f.density()) {
    t.ordinary_bytes += 8.0 * double(lat.cells());
    t.write_allocate_bytes += 8.0 * double(lat.cells());
  }
  return t;
}

void lattice_benchmark(const std::string& group, const std::vector<int>& threads, const std::string& kernel,
                       const Scheme& scheme, int n, const Timing& t, KernelIsa isa = KernelIsa::automatic,
                       const char* pass = nullptr) {
  for (const int th : threads) {
    json params = {{"kernel", kernel}, {"store", scheme.name}, {"n", n}, {"threads", th}};
    if (group == "isa") params["isa"] = isa == KernelIsa::baseline ? "baseline" : "automatic";
    if (pass) params["pass"] = pass;
    add(group, params, t,
        [=](benchmark::State& st) {
          std::string key = "periodic/" + kernel + "/" + scheme.name + "/" + std::to_string(n);
          if (isa == KernelIsa::baseline) key += "/baseline";
          auto& sc = g_cache.get<bench::Scene>(
              key, [&] { return bench::make_periodic(n, n, kernel, scheme.store, isa, scheme.storage); });
          set_threads(th);
          for (auto _ : st) sc.fluid->step();
          const auto& lat = sc.fluid->lattice();
          const bool in_place = sc.fluid->in_place();
          const bool nt = !in_place && sc.fluid->sweep().streaming(lat);
          const auto traffic = traffic_of(*sc.fluid);
          st.counters["cells"] = double(lat.cells());
          st.counters["streaming"] = nt;
          st.counters["in_place"] = in_place;
          st.counters["runtime_dispatch"] = sc.fluid->sweep().isa().find("run-time") != std::string::npos;
          st.counters["bytes_per_update"] = traffic.total() / double(lat.cells());
          st.counters["working_set_bytes"] = (in_place ? 1.0 : 2.0) * 9.0 * 8.0 * double(lat.padded_size());
          st.counters["load1"] = load1();
        });
  }
}

// The periodic kernels, the scenes and the DEM, whose ratios and rates the targets take, are
// registered twice (pass "first" and "last", in full mode), around the size sweep: each figure is
// the best over both passes, so that one busy spell of the shared machine does not set it.
const std::vector<const char*>& passes(const Settings& s) {
  static const std::vector<const char*> one{"first"}, two{"first", "last"};
  return s.smoke ? one : two;
}

void register_periodic(const Settings& s, const char* pass) {
  const int n = s.smoke ? 128 : 2048;
  const Timing t = lattice_timing(s, double(n) * n, 10);
  for (const char* kernel : {"bgk", "trt"})
    for (const Scheme& m : {kInPlace, kOrdinary, kStreaming, kAutomatic})
      lattice_benchmark("periodic", thread_counts(s), kernel, m, n, t, KernelIsa::automatic, pass);
}

void register_lattices(const Settings& s) {
  const std::vector<int> sizes = s.smoke ? std::vector<int>{32, 64}
                                         : std::vector<int>{64, 128, 256, 362, 512, 724, 1024, 1448, 2048, 2896, 4096};
  for (const int size : sizes)
    for (const Scheme& m : {kInPlace, kOrdinary, kStreaming})
      lattice_benchmark("size_sweep", thread_counts(s), "bgk", m, size, lattice_timing(s, double(size) * size, 10));
  // The row loop's instruction set: the build's own against the run-time choice (AVX-512 or AVX2 on
  // CPUs that have them, in builds without -march=native), in cache and memory-bound, one thread.
  for (const int size : s.smoke ? std::vector<int>{64} : std::vector<int>{256, 2048})
    for (const char* kernel : {"bgk", "trt"})
      for (const KernelIsa isa : {KernelIsa::baseline, KernelIsa::automatic})
        lattice_benchmark("isa", {1}, kernel, kAutomatic, size, lattice_timing(s, double(size) * size, 10), isa);
}

std::unique_ptr<bench::Scene> build_scene(const std::string& name, const Settings& s, int threads) {
  for (const UserScene& u : s.scenes)
    if (u.name == name) return bench::make_from_scene(u.name, u.file, u.overrides, threads);
  if (name == "channel") return s.smoke ? bench::make_channel(128, 32) : bench::make_channel(4096, 1024);
  if (name == "drag") return bench::make_drag(s.smoke ? 10 : 200);
  return s.smoke ? bench::make_het(300, 100, threads) : bench::make_het(600, 200, threads);
}

void register_scenes(const Settings& s, const char* pass) {
  std::vector<std::string> names{"channel", "drag", "het"};
  for (const UserScene& u : s.scenes) names.push_back(u.name);
  for (const std::string& name : names)
    for (const int th : thread_counts(s))
      for (const bool split : {false, true}) {
        // Engines are built with their thread count; the built-in fluid scenes do not depend on it.
        const UserScene* user = nullptr;
        for (const UserScene& u : s.scenes)
          if (u.name == name) user = &u;
        std::string key = "scene/" + name + "/" + pass;  // each pass from the initial state
        if (name == "het" || user) key.append("/").append(std::to_string(th));
        // Lattice nodes of each scene (full sizes: channel 4096 x 1024, drag 4400 x 820, HET-like 600 x 200).
        const double cells = user ? user->cells
                             : s.smoke ? 1e4 : name == "channel" ? 4194304.0 : name == "drag" ? 3608000.0 : 120000.0;
        // 20 repetitions of ~30 ms per pass: the cache-resident HET-like scene is the most exposed to
        // another tenant's bursts (its step time varied 2x between runs a minute apart).
        const Timing t = s.smoke ? Timing{1, 2} : Timing{20, iterations_for(cells, 5e7, 0.03)};
        add(split ? "scene_split" : "scene", {{"scene", name}, {"threads", th}, {"pass", pass}}, t,
            [=](benchmark::State& st) {
          auto& c = g_cache.get<SceneAndSplit>(key, [&] {
            auto p = std::make_unique<SceneAndSplit>();
            p->scene = build_scene(name, s, th);
            return p;
          });
          bench::Scene& sc = *c.scene;
          set_threads(th);
          if (!split) {
            for (auto _ : st) sc.step();
          } else {
            if (!c.split) c.split = std::make_unique<bench::SplitStepper>(sc);
            bench::StepSplit sum;
            for (auto _ : st) {
              const bench::StepSplit r = c.split->step();
              sum.mapping += r.mapping, sum.collide_stream += r.collide_stream, sum.boundaries += r.boundaries;
              sum.links += r.links, sum.forces += r.forces, sum.dem += r.dem, sum.fluid_step += r.fluid_step;
            }
            using C = benchmark::Counter;
            st.counters["mapping_s"] = C(sum.mapping, C::kAvgIterations);
            st.counters["collide_stream_s"] = C(sum.collide_stream, C::kAvgIterations);
            st.counters["boundaries_s"] = C(sum.boundaries, C::kAvgIterations);
            st.counters["links_s"] = C(sum.links, C::kAvgIterations);
            st.counters["forces_s"] = C(sum.forces, C::kAvgIterations);
            st.counters["dem_s"] = C(sum.dem, C::kAvgIterations);
            st.counters["fluid_step_s"] = C(sum.fluid_step, C::kAvgIterations);
          }
          const auto& lat = sc.fluid->lattice();
          st.counters["nx"] = lat.nx();
          st.counters["ny"] = lat.ny();
          st.counters["cells"] = double(lat.cells());
          st.counters["streaming"] = !sc.fluid->in_place() && sc.fluid->sweep().streaming(lat);
          st.counters["in_place"] = sc.fluid->in_place();
          st.counters["bytes_per_update"] = traffic_of(*sc.fluid).total() / double(lat.cells());
          st.counters["free_disks"] = double(sc.free_disks());
          st.counters["disks"] = sc.engine ? double(sc.engine->size()) : 0.0;
          st.counters["substeps"] = double(sc.substeps());
          st.counters["links"] = sc.coupler ? double(sc.coupler->particle_boundary().link_count()) : 0.0;
          st.counters["load1"] = load1();
        });
      }
}

void register_dem(const Settings& s, const char* pass) {
  const std::vector<long> sizes = s.smoke ? std::vector<long>{1000} : std::vector<long>{1000, 10000, 100000};
  for (const long n : sizes)
    for (const int th : thread_counts(s))
      add("dem", {{"disks", n}, {"threads", th}, {"pass", pass}},
          s.smoke ? Timing{1, 5} : Timing{15, iterations_for(double(n), 1e7, 0.03)}, [=](benchmark::State& st) {
        auto& p = g_cache.get<Packing>("dem/" + std::to_string(n) + "/" + std::to_string(th) + "/" + pass, [&] {
          auto q = std::make_unique<Packing>();
          q->engine = bench::make_bonded_packing(n, th);
          q->dt = q->engine->critical_time_step().dt_allowed;
          q->engine->run(10, q->dt);  // warm-up: neighbour list built, loads evaluated
          return q;
        });
        // All of a repetition's steps in one Engine::run, the call the coupler's sub-cycling makes
        // (one parallel session; Engine::step alone opens one per step, about 3 us more).
        const long batch = st.max_iterations;
        while (st.KeepRunningBatch(batch)) p.engine->run(batch, p.dt);
        const auto en = p.engine->energies();
        st.counters["disks"] = double(n);
        st.counters["coordination"] = 2.0 * double(en.n_contacts) / double(n);
        st.counters["bonds_per_disk"] = double(en.n_bonds) / double(n);
        st.counters["rebuilds"] = double(p.engine->stats().neighbour_rebuilds);
        st.counters["load1"] = load1();
      });
}

// ---- determinism ----------------------------------------------------------------------------

json determinism(const Settings& s) {
  json checks = json::array();
  const auto record = [&](const std::string& what, long steps, bool same) {
    checks.push_back({{"check", what}, {"steps", steps}, {"bitwise_identical", same}});
    std::printf("determinism: %-70s %s\n", what.c_str(), same ? "identical" : "DIFFERENT");
  };
  const auto run = [](bench::Scene& sc, int threads, long steps) {
    set_threads(threads);
    for (long i = 0; i < steps; ++i) sc.step();
  };
  const long steps = s.smoke ? 6 : 40;
  {
    constexpr auto two = lb::Storage::two_lattice;
    auto a = bench::make_channel(512, 256, StoreMode::streaming, two), b = bench::make_channel(512, 256, StoreMode::streaming, two);
    run(*a, 1, steps);
    run(*b, 2, steps);
    record("channel 512x256 BGK, streaming stores: 1 vs 2 threads", steps, bench::same_state(*a, *b));
    auto c = bench::make_channel(512, 256, StoreMode::ordinary, two);
    run(*c, 2, steps);
    record("channel 512x256 BGK, 2 threads: streaming vs ordinary stores", steps, bench::same_state(*b, *c));
    auto d = bench::make_channel(512, 256, StoreMode::automatic, lb::Storage::in_place);
    auto e = bench::make_channel(512, 256, StoreMode::automatic, lb::Storage::in_place);
    run(*d, 1, steps + 1);
    run(*e, 2, steps + 1);
    record("channel 512x256 BGK, in place (AA): 1 vs 2 threads", steps + 1, bench::same_state(*d, *e));
    run(*c, 2, 1);
    record("channel 512x256 BGK, 2 threads: in place (AA) vs two lattices", steps + 1, bench::same_state(*e, *c));
  }
  {
    constexpr auto two = lb::Storage::two_lattice;
    auto a = bench::make_periodic(384, 256, "trt", StoreMode::streaming, KernelIsa::automatic, two);
    auto b = bench::make_periodic(384, 256, "trt", StoreMode::streaming, KernelIsa::automatic, two);
    run(*a, 1, steps);
    run(*b, 2, steps);
    record("periodic 384x256 TRT, streaming stores: 1 vs 2 threads", steps, bench::same_state(*a, *b));
    auto c = bench::make_periodic(384, 256, "trt", StoreMode::automatic, KernelIsa::automatic, lb::Storage::in_place);
    run(*c, 2, steps);
    record("periodic 384x256 TRT, 2 threads: in place (AA) vs two lattices", steps, bench::same_state(*b, *c));
  }
  {
    const long het_steps = s.smoke ? 3 : 20;
    auto a = bench::make_het(600, 200, 1), b = bench::make_het(600, 200, 2);
    run(*a, 1, het_steps);
    run(*b, 2, het_steps);
    record("HET-like 600x200 coupled (LB + disks): 1 vs 2 threads", het_steps, bench::same_state(*a, *b));
  }
  set_threads(1);
  return checks;
}

// ---- command line ---------------------------------------------------------------------------

Settings parse(int& argc, char** argv) {
  Settings s;
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&](const std::string& flag) -> std::string {
      if (a.rfind(flag + "=", 0) == 0) return a.substr(flag.size() + 1);
      if (i + 1 >= argc) throw std::invalid_argument(flag + " needs a value");
      return argv[++i];
    };
    if (a == "--smoke")
      s.smoke = true;
    else if (a == "--json" || a.rfind("--json=", 0) == 0)
      s.json_path = value("--json");
    else if (a == "--max-threads" || a.rfind("--max-threads=", 0) == 0)
      s.max_threads = std::stoi(value("--max-threads"));
    else if (a == "--stream-mib" || a.rfind("--stream-mib=", 0) == 0)
      s.stream_mib = std::stod(value("--stream-mib"));
    else if (a == "--scene" || a.rfind("--scene=", 0) == 0) {
      const std::string v = value("--scene");
      const auto eq = v.find('=');
      if (eq == std::string::npos || eq == 0) throw std::invalid_argument("--scene expects NAME=FILE, got '" + v + "'");
      s.scenes.push_back({v.substr(0, eq), v.substr(eq + 1), {}, 0});
    } else if (a == "--scene-set" || a.rfind("--scene-set=", 0) == 0) {
      const std::string v = value("--scene-set");
      const auto eq = v.find('=');
      UserScene* u = nullptr;
      for (UserScene& c : s.scenes)
        if (eq != std::string::npos && c.name == v.substr(0, eq)) u = &c;
      if (!u) throw std::invalid_argument("--scene-set expects NAME=key=value of a --scene given before, got '" + v + "'");
      u->overrides.push_back(v.substr(eq + 1));
    }
    else
      argv[out++] = argv[i];
  }
  argc = out;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  Settings s;
  try {
    s = parse(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lbde_bench: %s\n", e.what());
    return 2;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  for (UserScene& u : s.scenes) {  // a bad scene file fails here, with the loader's one line
    try {
      u.cells = double(bench::make_from_scene(u.name, u.file, u.overrides, 1)->nodes());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "lbde_bench: --scene %s: %s\n", u.name.c_str(), e.what());
      return 2;
    }
  }

  json out;
  out["schema"] = "lbde_bench/1";
  out["mode"] = s.smoke ? "smoke" : "full";
  out["started"] = now_iso();
  const auto l0 = bench::load_average();
  out["load_average_start"] = {l0[0], l0[1], l0[2]};
  out["machine"] = bench::machine_info();
  out["build"] = bench::build_info();
  out["build"]["copy_isa"] = bench::CopyArrays::isa();
  out["determinism"] = determinism(s);

  register_stream(s, "first");
  const auto& ps = passes(s);
  register_periodic(s, ps.front());
  register_scenes(s, ps.front());
  register_dem(s, ps.front());
  register_lattices(s);  // size sweep and instruction sets, between the two passes
  if (ps.size() > 1) {
    register_periodic(s, ps.back());
    register_scenes(s, ps.back());
    register_dem(s, ps.back());
  }
  register_stream(s, "last");
  Collector reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  g_cache.clear();

  json list = json::array();
  for (const Entry& e : g_entries) {
    const auto it = g_runs.find(e.name);
    if (it == g_runs.end()) continue;  // filtered out
    list.push_back({{"name", e.name}, {"group", e.group}, {"params", e.params}, {"repetitions", it->second}});
  }
  out["benchmarks"] = list;
  const auto l1 = bench::load_average();
  out["load_average_end"] = {l1[0], l1[1], l1[2]};
  out["finished"] = now_iso();

  // Written to a temporary file and renamed: a reader never sees half a file.
  const std::filesystem::path path(s.json_path), tmp(s.json_path + ".tmp");
  {
    std::ofstream f(tmp);
    f << out.dump(2) << "\n";
    if (!f) {
      std::fprintf(stderr, "lbde_bench: cannot write %s\n", tmp.c_str());
      return 1;
    }
  }
  std::filesystem::rename(tmp, path);
  std::printf("lbde_bench: wrote %s\n", path.c_str());
  bool same = true;
  for (const auto& c : out["determinism"]) same = same && c["bitwise_identical"].get<bool>();
  return same ? 0 : 1;
}
