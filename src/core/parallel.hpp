// Threads for the per-grain and per-pair loops (OpenMP). Every parallel loop in the
// engine writes only to its own index (a grain, or a pair's two slots, see PairList), so
// results are the same bits for any thread count; reductions are max/or only, which are
// exact in any order.
#pragma once

#include <omp.h>

#include <algorithm>
#include <cstddef>

namespace sedonset {

/// Below this many grains a step is too short to share: fork/join would cost more.
inline constexpr std::size_t kMinGrainsPerThread = 1000;

/// For a large per-grain lambda of a hot pass, after its parameter list: GCC stops
/// inlining a lambda into parallel_for's (or parallel_max's) two loops (one thread, a
/// team) once it is large, and a call per grain then costs more than the work it saves
/// elsewhere (docs/PERFORMANCE.md, "Tried and not kept").
#define SEDONSET_INLINE __attribute__((always_inline))

/// Threads to use for a loop over n items with `threads` configured.
inline int team_size(int threads, std::size_t n) {
  if (threads <= 1) return 1;
  const auto most = static_cast<int>(n / kMinGrainsPerThread);
  return most < 1 ? 1 : (threads < most ? threads : most);
}

/// First item of block t of T equal blocks of n items (block t ends where t + 1 begins).
inline std::size_t block_begin(std::size_t n, int t, int T) {
  return n * static_cast<std::size_t>(t) / static_cast<std::size_t>(T);
}

/// f(i) for i in [0, n) on `team` threads, static blocks. With one thread no OpenMP region
/// is entered at all (an empty fork/join still costs microseconds, a whole small step).
template <class F>
inline void parallel_for(int team, std::size_t n, F&& f) {
  if (team <= 1) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
#pragma omp parallel for schedule(static) num_threads(team)
  for (std::size_t i = 0; i < n; ++i) f(i);
}

/// max(0, f(0), …, f(n − 1)), as parallel_for (a max is exact in any order).
template <class F>
inline double parallel_max(int team, std::size_t n, F&& f) {
  double m = 0.0;
  if (team <= 1) {
    for (std::size_t i = 0; i < n; ++i) m = std::max(m, f(i));
    return m;
  }
#pragma omp parallel for schedule(static) num_threads(team) reduction(max : m)
  for (std::size_t i = 0; i < n; ++i) m = std::max(m, f(i));
  return m;
}

}  // namespace sedonset
