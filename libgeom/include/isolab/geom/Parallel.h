#pragma once
/// @file Parallel.h
/// @brief The one parallel loop of the cores and plugins, on oneTBB: a `threads` option (0: every
/// core), progress reported from the calling thread only, cancellation between chunks.
///
/// TBB stays inside libgeom/src/Parallel.cpp; callers need neither its headers nor its link.

#include <cstdint>
#include <functional>

namespace isolab::geom {

/// The workers a `threads` option asks for: n > 0 gives n, anything else every core this process
/// may use (tbb::info::default_concurrency(), which honours the CPU affinity mask). For sizing
/// per-thread buffers; parallelFor never runs more workers than that.
int workerCount(int threads);

struct ParallelOptions {
    /// Workers: n > 0 at most n (1: the calling thread alone, no task spawned); <= 0 every core
    /// (the caller's TBB arena, so an enclosing task_arena's limit holds).
    int threads = 0;
    /// The most indices one call of the body gets. Chunks are split from [0, count) by halving
    /// until they hold at most `grain` indices, so their bounds do not depend on the scheduling.
    int64_t grain = 1;
    /// Called after each chunk the calling thread finishes (never from another thread, never
    /// concurrently) with the finished fraction of [0, count); returning false cancels.
    std::function<bool(double fraction)> progress;
};

/// Calls body(begin, end) once for each chunk [begin, end) of [0, count), on up to
/// options.threads workers, the calling thread among them. Chunks run in any order and at once:
/// the body writes only what its indices own (merge per-chunk results by index afterwards to stay
/// deterministic). A body returning false, or progress returning false, stops the loop: chunks
/// not yet started are skipped, running ones finish. An exception thrown by the body stops the
/// loop and is rethrown here.
/// @return true when every chunk ran and returned true.
bool parallelFor(int64_t count, const std::function<bool(int64_t begin, int64_t end)>& body, const ParallelOptions& options = {});

}  // namespace isolab::geom
