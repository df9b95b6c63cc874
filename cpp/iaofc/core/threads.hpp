// The most threads any parallel call of the library may be asked for. libgomp ends the
// process when it cannot create the threads of a team, so an absurd count must be refused
// (by name, as std::invalid_argument) before it reaches OpenMP. One limit for every layer.
#pragma once

namespace iaofc::core {

constexpr int kMaxThreads = 1024;

}  // namespace iaofc::core
