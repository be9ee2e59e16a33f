#pragma once
/// @file FluidParallel.h
/// @brief The fluid solvers' loops on geom::parallelFor (internal). The work is cut into fixed
/// chunks of [0, count) whose bounds depend on count and the chunk size only, never on the thread
/// count; reductions are computed per chunk and combined in chunk order, so a simulation gives the
/// same bits on any number of threads.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "isolab/geom/Parallel.h"

namespace isolab::animation::detail {

/// Indices per chunk of the grid and particle loops: large enough that a chunk costs far more than
/// scheduling it, small enough for 2 to 16 workers to balance on a 64³ grid.
inline constexpr std::int64_t kFluidChunk = 4096;

/// Calls body(begin, end) once for each chunk [c·chunk, min(count, (c+1)·chunk)) of [0, count), on
/// up to @p threads workers (0: every core). The body writes only what its indices own.
inline void forEachChunk(int threads, std::int64_t count, const std::function<void(std::int64_t, std::int64_t)>& body,
                         std::int64_t chunk = kFluidChunk) {
    if (count <= 0) return;
    const std::int64_t chunks = (count + chunk - 1) / chunk;
    geom::ParallelOptions options;
    options.threads = threads;
    geom::parallelFor(
        chunks,
        [&](std::int64_t c0, std::int64_t c1) {
            for (std::int64_t c = c0; c < c1; ++c) body(c * chunk, std::min(count, (c + 1) * chunk));
            return true;
        },
        options);
}

/// partial(begin, end) of every chunk of forEachChunk, by chunk index.
inline std::vector<double> partialsOverChunks(int threads, std::int64_t count, const std::function<double(std::int64_t, std::int64_t)>& partial,
                                              std::int64_t chunk = kFluidChunk) {
    std::vector<double> partials(std::size_t(std::max<std::int64_t>(0, (count + chunk - 1) / chunk)), 0.0);
    forEachChunk(threads, count, [&](std::int64_t b, std::int64_t e) { partials[std::size_t(b / chunk)] = partial(b, e); }, chunk);
    return partials;
}

/// Σ partial(begin, end) over the chunks of forEachChunk, added in chunk order.
inline double sumOverChunks(int threads, std::int64_t count, const std::function<double(std::int64_t, std::int64_t)>& partial,
                            std::int64_t chunk = kFluidChunk) {
    double total = 0;
    for (double s : partialsOverChunks(threads, count, partial, chunk)) total += s;
    return total;
}

/// max partial(begin, end) over the chunks (0 for none); NaN when any chunk gives NaN.
inline double maxOverChunks(int threads, std::int64_t count, const std::function<double(std::int64_t, std::int64_t)>& partial,
                            std::int64_t chunk = kFluidChunk) {
    double m = 0;
    for (double v : partialsOverChunks(threads, count, partial, chunk)) {
        if (std::isnan(v)) return std::numeric_limits<double>::quiet_NaN();
        m = std::max(m, v);
    }
    return m;
}

}  // namespace isolab::animation::detail
