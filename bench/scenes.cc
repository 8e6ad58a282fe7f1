// Named benchmark scenes: whole simulations, timed end to end.
//
//   icedem_scenes [--duration S] [--list] [SCENE ...]      (no scene: drift-field)
//
// Each prints floes, steps, wall seconds, floe-steps per second, mean contacts per floe,
// the process's peak resident memory and how often the broad phase rebuilt its
// candidate list. Timing uses the wall clock outside World::step, which itself reads no
// clock. --duration S simulates S seconds instead of the scene's own duration (a
// profiler's shorter look at a large scene). The scenes are listed in scene_world.h.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "bench/scene_world.h"

namespace icedem::bench {
namespace {

long peak_rss_kib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

void run_scene(const SceneSpec& spec) {
  World world = make_scene_world(spec);
  const auto steps = static_cast<int64_t>(spec.duration_s / world.time_step());

  double contact_sum = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (int64_t n = 0; n < steps; ++n) {
    world.step();
    contact_sum += world.stats().contacts;
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double floes = static_cast<double>(world.floe_count());
  const double floe_steps = floes * static_cast<double>(steps);
  std::printf(
      "%-18s floes %6.0f  steps %7lld  dt %.4f s  wall %8.3f s  floe-steps/s %10.0f  "
      "contacts/floe %.3f  ice load %.3g N  peak RSS %ld MiB  broad-phase rebuilds %llu\n",
      spec.name, floes, static_cast<long long>(steps), world.time_step(), wall_s,
      floe_steps / wall_s, contact_sum / std::max(1.0, static_cast<double>(steps)) / floes,
      norm(world.contact_load(0).force), peak_rss_kib() / 1024,
      static_cast<unsigned long long>(world.broad_phase().rebuilds()));
}

}  // namespace
}  // namespace icedem::bench

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && args[0] == "--list") {
    for (const auto& s : icedem::bench::kScenes) std::printf("%-18s %s\n", s.name, s.description);
    return 0;
  }
  std::vector<icedem::bench::SceneSpec> specs;
  if (!icedem::bench::scenes_from_args(args, {"drift-field"}, &specs)) return 2;
  for (const auto& spec : specs) icedem::bench::run_scene(spec);
  return 0;
}
