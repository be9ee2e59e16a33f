#include "isolab/geom/Parallel.h"

#include <algorithm>
#include <atomic>
#include <thread>

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

namespace isolab::geom {
namespace {

/// Calls chunk(begin, end) in index order on the chunks tbb::blocked_range splits [begin, end)
/// into (halves, the middle at begin + size / 2, until at most `grain`); false stops.
template <class Chunk>
bool forEachChunkInOrder(int64_t begin, int64_t end, int64_t grain, Chunk& chunk) {
    if (end - begin <= grain) return chunk(begin, end);
    const int64_t middle = begin + (end - begin) / 2;
    return forEachChunkInOrder(begin, middle, grain, chunk) && forEachChunkInOrder(middle, end, grain, chunk);
}

}  // namespace

int workerCount(int threads) { return threads > 0 ? threads : std::max(1, tbb::info::default_concurrency()); }

bool parallelFor(int64_t count, const std::function<bool(int64_t begin, int64_t end)>& body, const ParallelOptions& options) {
    if (count <= 0) return true;
    const int64_t grain = std::max<int64_t>(1, options.grain);
    const auto fraction = [count](int64_t done) { return static_cast<double>(done) / static_cast<double>(count); };
    if (options.threads == 1 || count <= grain) {
        // The same chunks, in order on this thread: no task, no arena.
        auto chunk = [&](int64_t begin, int64_t end) { return body(begin, end) && (!options.progress || options.progress(fraction(end))); };
        return forEachChunkInOrder(0, count, grain, chunk);
    }

    const std::thread::id caller = std::this_thread::get_id();
    std::atomic<int64_t> done{0};
    std::atomic<bool> stopped{false};
    tbb::task_group_context context;
    auto loop = [&] {
        // simple_partitioner: chunks are the deterministic halvings down to `grain`.
        tbb::parallel_for(
            tbb::blocked_range<int64_t>(0, count, static_cast<std::size_t>(grain)),
            [&](const tbb::blocked_range<int64_t>& chunk) {
                if (stopped.load(std::memory_order_relaxed)) return;
                if (!body(chunk.begin(), chunk.end())) {
                    stopped = true;
                    context.cancel_group_execution();
                    return;
                }
                const int64_t finished = done.fetch_add(static_cast<int64_t>(chunk.size()), std::memory_order_relaxed) + static_cast<int64_t>(chunk.size());
                if (options.progress && std::this_thread::get_id() == caller && !options.progress(fraction(finished))) {
                    stopped = true;
                    context.cancel_group_execution();
                }
            },
            tbb::simple_partitioner(), context);
    };
    // An arena of its own only to run on fewer workers than the caller's arena offers.
    if (options.threads > 0 && options.threads < tbb::this_task_arena::max_concurrency()) {
        tbb::task_arena arena(options.threads);
        arena.execute(loop);
    } else {
        loop();
    }
    return !stopped.load();
}

}  // namespace isolab::geom
