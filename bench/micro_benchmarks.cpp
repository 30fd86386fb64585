// Google Benchmark micro-benchmarks of the hot parts: contact kernel, neighbour build, full step.
#include <benchmark/benchmark.h>

#include <random>

#include "siloscope/dem/contact_batch.hpp"
#include "siloscope/dem/contact_law.hpp"
#include "siloscope/dem/simulation.hpp"

using namespace siloscope::dem;

namespace {

// A dense random packing-like cloud: beads on a jittered cubic lattice at spacing 0.98 d, so
// every bead touches its neighbours, in a cylinder of radius R.
Simulation lattice_column(int n, double radius) {
  SimulationSettings s;
  s.walls[1].position = radius;
  Simulation sim(s);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.005, 0.005);
  const double a = 0.98;
  int placed = 0;
  for (int k = 0; placed < n; ++k)
    for (int j = -int(radius); j <= int(radius) && placed < n; ++j)
      for (int i = -int(radius); i <= int(radius) && placed < n; ++i) {
        const Vec3 x(i * a + jitter(rng), j * a + jitter(rng), 0.5 + k * a + jitter(rng));
        if (std::hypot(x.x(), x.y()) > radius - 0.6) continue;
        sim.add_particle(x, Vec3::Zero(), 0.5, 1.0);
        ++placed;
      }
  return sim;
}

}  // namespace

static void BM_ContactKernel(benchmark::State& state) {
  const ContactParameters p{2e5, 2e5 * 2 / 7, 50, 0, 0.5};
  ContactState c;
  c.overlap = 1e-3;
  c.normal = Vec3(0.2, 0.3, 0.9).normalized();
  c.relative_velocity = Vec3(0.01, -0.02, 0.03);
  Vec3 shear(1e-5, 2e-5, 0);
  for (auto _ : state) {
    const ContactForce f = hertz_history_force(p, c, shear, 1e-4);
    benchmark::DoNotOptimize(f);
    shear = f.shear;
  }
}
BENCHMARK(BM_ContactKernel);

// The force loop's lane kernel: 48 touching contacts with their histories in lanes, per instruction set
// (state.range(0) = KernelIsa); items are contacts.
static void BM_ContactBatch(benchmark::State& state) {
  const auto isa = static_cast<KernelIsa>(state.range(0));
  if (!kernel_isa_available(isa)) {
    state.SkipWithError("instruction set not available here");
    return;
  }
  state.SetLabel(std::string(kernel_isa_name(isa)));
  const ContactParameters p{2e5, 2e5 * 2 / 7, 50, 0, 0.5};
  ContactBatch batch(isa);
  constexpr int kContacts = 48;
  batch.reset(kContacts);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ShearLanes history;
  history.assign(kContacts);
  for (int q = 0; q < kContacts; ++q) {
    batch.add(0.999 * Vec3(u(rng), u(rng), u(rng)).normalized(), 0.01 * Vec3(u(rng), u(rng), u(rng)),
              Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), u(rng), u(rng)), 0.5, 0.5, 1.0, 1.0);
    history.set(q, 1e-5 * Vec3(u(rng), u(rng), 0));
  }
  for (auto _ : state) {
    batch.evaluate(p, 1e-4, history.block_at(0));
    benchmark::DoNotOptimize(batch.get(kForce, 0));
  }
  state.SetItemsProcessed(state.iterations() * kContacts);
}
BENCHMARK(BM_ContactBatch)->DenseRange(0, 2);

static void BM_NeighborBuild(benchmark::State& state) {
  Simulation sim = lattice_column(static_cast<int>(state.range(0)), 10.0);
  NeighborList list;
  for (auto _ : state) {
    list.rebuild(sim.particles(), 0.3, nullptr);
    benchmark::DoNotOptimize(list.pairs().pair_count());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_NeighborBuild)->Arg(20000)->Unit(benchmark::kMillisecond);

static void BM_Step(benchmark::State& state) {
  Simulation sim = lattice_column(static_cast<int>(state.range(0)), 10.0);
  sim.run(10);
  for (auto _ : state) sim.step();
  state.SetItemsProcessed(state.iterations() * state.range(0));  // particle-steps
}
BENCHMARK(BM_Step)->Arg(20000)->Unit(benchmark::kMillisecond);

// The integrator and wall checks alone: beads far apart, no pair contacts, no rebuilds.
static void BM_StepNoContacts(benchmark::State& state) {
  SimulationSettings s;
  s.gravity = Vec3::Zero();
  s.walls[1].position = 1e3;
  Simulation sim(s);
  for (int i = 0; i < state.range(0); ++i) sim.add_particle(Vec3(3.0 * (i % 100), 3.0 * (i / 100), 10.0), Vec3::Zero(), 0.5, 1.0);
  sim.run(1);
  for (auto _ : state) sim.step();
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_StepNoContacts)->Arg(20000)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
