#include "iaofc/sim/batch.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <functional>
#include <memory>
#include <stdexcept>

#include "iaofc/core/first_error.hpp"
#include "iaofc/core/interrupt.hpp"
#include "iaofc/core/threads.hpp"

namespace iaofc::sim {

std::vector<BatchJob> batch_jobs(std::size_t nc, std::size_t nm, const std::vector<std::uint64_t>& seeds) {
  std::vector<BatchJob> jobs;
  jobs.reserve(nc * nm * seeds.size());
  for (std::size_t c = 0; c < nc; ++c)
    for (std::size_t m = 0; m < nm; ++m)
      for (std::uint64_t s : seeds) jobs.push_back({static_cast<int>(c), static_cast<int>(m), s});
  return jobs;
}

std::vector<EpisodeResult> run_batch(const std::vector<Map>& maps, const std::vector<const Controller*>& controllers,
                                     const std::vector<BatchJob>& jobs, const EpisodeOptions& options, int threads,
                                     std::vector<Trace>* traces) {
  validate_options(options);
  // libgomp ends the process when it cannot create a team's threads: refuse absurd counts.
  if (threads > core::kMaxThreads)
    throw std::invalid_argument("threads: must be at most " + std::to_string(core::kMaxThreads) + ", got " +
                                std::to_string(threads));
  for (std::size_t k = 0; k < controllers.size(); ++k)
    if (!controllers[k]) throw std::invalid_argument("controllers[" + std::to_string(k) + "]: null");
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    if (jobs[k].controller < 0 || static_cast<std::size_t>(jobs[k].controller) >= controllers.size())
      throw std::invalid_argument("jobs[" + std::to_string(k) + "].controller: out of range");
    if (jobs[k].map < 0 || static_cast<std::size_t>(jobs[k].map) >= maps.size())
      throw std::invalid_argument("jobs[" + std::to_string(k) + "].map: out of range");
  }
  for (std::size_t m = 0; m < maps.size(); ++m) {
    try {
      validate_map(maps[m]);
      validate_options(options, maps[m]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("maps[" + std::to_string(m) + "]: " + e.what());
    }
  }
  std::vector<EpisodeResult> results(jobs.size());
  if (traces) traces->assign(jobs.size(), Trace{});
  // No more threads than jobs (results do not depend on the number of threads).
  const int n_threads = static_cast<int>(
      std::min<std::size_t>(threads > 0 ? threads : omp_get_max_threads(), std::max<std::size_t>(1, jobs.size())));
  core::FirstError errors;  // nothing may leave the parallel region (std::terminate)
  // Episodes poll the caller's interrupt (if any) every few steps; the calling thread, out of
  // jobs, keeps polling it while the others finish theirs.
  core::Interrupt* const interrupt = core::Interrupt::current();
  const std::function<void()> poll =
      interrupt ? std::function<void()>([interrupt] { interrupt->poll(); }) : std::function<void()>();
  std::atomic<long> finished{0};
  const long n_jobs = static_cast<long>(jobs.size());
#pragma omp parallel num_threads(n_threads)
  {
    // Per thread: a World per map (built on first use, reset per episode) and a clone
    // of every controller.
    std::vector<std::unique_ptr<World>> worlds;
    std::vector<std::unique_ptr<Controller>> mine;
#pragma omp for schedule(dynamic, 1) nowait
    for (long k = 0; k < n_jobs; ++k) {
      if (!errors.failed()) errors.run([&] {
        if (worlds.empty()) {
          worlds.resize(maps.size());
          mine.resize(controllers.size());
        }
        const BatchJob& j = jobs[static_cast<std::size_t>(k)];
        if (!worlds[j.map]) worlds[j.map] = std::make_unique<World>(maps[j.map]);
        if (!mine[j.controller]) mine[j.controller] = controllers[j.controller]->clone();
        EpisodeOptions o = options;
        o.seed = j.seed;
        results[static_cast<std::size_t>(k)] =
            run_episode(*worlds[j.map], *mine[j.controller], o,
                        traces ? &(*traces)[static_cast<std::size_t>(k)] : nullptr, poll);
      });
      finished.fetch_add(1);
    }
    if (interrupt && interrupt->on_owner())
      errors.run([&] { interrupt->poll_until([&] { return finished.load() == n_jobs || errors.failed(); }); });
  }
  errors.rethrow();
  return results;
}

}  // namespace iaofc::sim
