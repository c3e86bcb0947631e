// Heap allocations in the DEM engine's steady step loop (issue 15: "no allocation in the steady
// state"). Every malloc/calloc/realloc of the process (segflow, libstdc++, libgomp) is counted
// through glibc's __libc_* entry points, over 1000 steps after a warm-up, on a sheared periodic
// box with Verlet-list rebuilds inside the counted window.
//   build/validation/dem/segflow_dem_alloc [particles_per_edge=14] [threads=1]
#include <omp.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "dem/engine.hpp"

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
}
namespace {
std::atomic<long> g_calls{0};
std::atomic<bool> g_on{false};
inline void count() {
  if (g_on.load(std::memory_order_relaxed)) g_calls.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace
extern "C" {
void* malloc(std::size_t n) {
  count();
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) {
  count();
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  count();
  return __libc_realloc(p, n);
}
}

using namespace segflow::dem;

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 14;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 1;
  omp_set_num_threads(threads);
  const double d = 0.009, a = 1.1 * d, L = n * a;
  Domain dom;
  dom.lo = {0, 0, 0};
  dom.hi = {L, L, L};
  dom.periodic = {true, true, true};
  Material m;
  m.E = 1e7;
  m.nu = 0.3;
  m.rho = 2500;
  m.mu = 0.5;
  EngineConfig cfg;
  cfg.gravity = {0, 0, 0};
  cfg.normal_law = "hertz";
  cfg.v_char = 1.0;
  Engine eng(dom, {m}, cfg);
  unsigned s = 12345;
  auto rnd = [&] { return (s = s * 1103515245u + 12345u) / 4294967296.0 - 0.5; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        eng.add_particle({(i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a}, 0.5 * d * (1 + 0.1 * rnd()), 0,
                         {0.5 * rnd() + 0.3 * ((k + 0.5) * a / L - 0.5), 0.5 * rnd(), 0.5 * rnd()});
  eng.initialize();
  eng.run(2000);  // warm-up: buffers reach their steady sizes
  const long r0 = eng.rebuild_count();
  g_on = true;
  eng.run(1000);
  g_on = false;
  std::printf("particles %zu, threads %d, dt %.3g s: %ld heap allocations in 1000 steps (%ld list rebuilds)\n",
              eng.size(), threads, eng.dt(), g_calls.load(), eng.rebuild_count() - r0);
  return 0;
}
