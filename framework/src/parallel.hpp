#pragma once
// OpenMP helpers of the kernel (private). Work is split into contiguous chunks in index order and
// every result is written to a position fixed by the data, never by the thread: a run gives
// bitwise the same numbers with any thread count.
#include <cstddef>
#include <utility>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace gmix::par {
/// Below this many items a loop runs on one thread (a parallel region costs more than it saves).
constexpr std::size_t kMinWork = 4096;
inline int thread_id() {
#ifdef _OPENMP
    return omp_get_thread_num();
#else
    return 0;
#endif
}
inline int team_size() {
#ifdef _OPENMP
    return omp_get_num_threads();
#else
    return 1;
#endif
}
inline int max_threads() {
#ifdef _OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
}
/// [begin, end) of chunk t of T over n items.
inline std::pair<std::size_t, std::size_t> chunk(std::size_t n, int t, int T) {
    return {n * static_cast<std::size_t>(t) / static_cast<std::size_t>(T),
            n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(T)};
}
} // namespace gmix::par
