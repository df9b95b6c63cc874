// Many episodes at once: every (controller, map, seed) combination, in parallel with
// OpenMP, one World per (thread, map) and one controller clone per thread. Deterministic:
// results do not depend on the number of threads.
#pragma once
#include <cstdint>
#include <vector>

#include "iaofc/sim/controller.hpp"
#include "iaofc/sim/episode.hpp"
#include "iaofc/sim/map.hpp"

namespace iaofc::sim {

struct BatchJob {
  int controller = 0, map = 0;
  std::uint64_t seed = 0;
};

// Jobs in the order controller-major, then map, then seed.
std::vector<BatchJob> batch_jobs(std::size_t num_controllers, std::size_t num_maps,
                                 const std::vector<std::uint64_t>& seeds);

// threads <= 0: OpenMP's default. `options.seed` is replaced by each job's seed.
// If traces is not null it receives one trace per job.
std::vector<EpisodeResult> run_batch(const std::vector<Map>& maps,
                                     const std::vector<const Controller*>& controllers,
                                     const std::vector<BatchJob>& jobs,
                                     const EpisodeOptions& options, int threads = 0,
                                     std::vector<Trace>* traces = nullptr);

}  // namespace iaofc::sim
