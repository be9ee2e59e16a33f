#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "isolab/geom/Parallel.h"

using isolab::geom::ParallelOptions;
using isolab::geom::parallelFor;
using isolab::geom::workerCount;

TEST_CASE("parallelFor: every index runs exactly once, in chunks of at most grain", "[libgeom][parallel]") {
    const int threads = GENERATE(0, 1, 2, 3);
    const int64_t grain = GENERATE(1, 7, 64);
    const int64_t count = GENERATE(1, 100, 5000);
    CAPTURE(threads, grain, count);
    std::vector<std::atomic<int>> hits(static_cast<std::size_t>(count));
    std::atomic<int64_t> largest{0};
    ParallelOptions options;
    options.threads = threads;
    options.grain = grain;
    const bool finished = parallelFor(count, [&](int64_t begin, int64_t end) {
        REQUIRE(begin < end);
        int64_t seen = largest.load();
        while (end - begin > seen && !largest.compare_exchange_weak(seen, end - begin)) {}
        for (int64_t i = begin; i < end; ++i) ++hits[static_cast<std::size_t>(i)];
        return true;
    }, options);
    CHECK(finished);
    CHECK(largest.load() <= grain);
    CHECK(std::all_of(hits.begin(), hits.end(), [](const std::atomic<int>& h) { return h.load() == 1; }));
}

TEST_CASE("parallelFor: the chunks do not depend on the thread count", "[libgeom][parallel]") {
    auto chunksOf = [](int threads) {
        std::mutex mutex;
        std::vector<std::pair<int64_t, int64_t>> chunks;
        ParallelOptions options;
        options.threads = threads;
        options.grain = 10;
        REQUIRE(parallelFor(1000, [&](int64_t begin, int64_t end) {
            const std::lock_guard lock(mutex);
            chunks.emplace_back(begin, end);
            return true;
        }, options));
        std::sort(chunks.begin(), chunks.end());
        return chunks;
    };
    const auto one = chunksOf(1), two = chunksOf(2), all = chunksOf(0);
    CHECK(one.size() == 128);  // 1000 halved seven times: chunks of 7 or 8 indices
    CHECK(one == two);
    CHECK(one == all);
}

TEST_CASE("parallelFor: no more workers than the threads option", "[libgeom][parallel]") {
    const int threads = GENERATE(1, 2);
    CAPTURE(threads);
    std::atomic<int> running{0}, most{0};
    ParallelOptions options;
    options.threads = threads;
    REQUIRE(parallelFor(64, [&](int64_t, int64_t) {
        const int now = ++running;
        int seen = most.load();
        while (now > seen && !most.compare_exchange_weak(seen, now)) {}
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        --running;
        return true;
    }, options));
    CHECK(most.load() <= threads);
    CHECK(workerCount(threads) == threads);
    CHECK(workerCount(0) >= 1);
}

TEST_CASE("parallelFor: progress comes from the calling thread only, rising to 1", "[libgeom][parallel]") {
    const int threads = GENERATE(1, 2, 0);
    CAPTURE(threads);
    const std::thread::id caller = std::this_thread::get_id();
    std::vector<double> reported;
    bool otherThread = false;
    ParallelOptions options;
    options.threads = threads;
    options.progress = [&](double f) {
        otherThread = otherThread || std::this_thread::get_id() != caller;
        reported.push_back(f);
        return true;
    };
    REQUIRE(parallelFor(200, [](int64_t, int64_t) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
        return true;
    }, options));
    CHECK_FALSE(otherThread);
    REQUIRE_FALSE(reported.empty());
    CHECK(std::is_sorted(reported.begin(), reported.end()));
    CHECK(reported.front() > 0);
    CHECK(reported.back() <= 1.0);
    if (threads == 1) CHECK(reported.back() == 1.0);
}

TEST_CASE("parallelFor: progress returning false cancels, the chunks not started are skipped", "[libgeom][parallel]") {
    const int threads = GENERATE(1, 2, 0);
    CAPTURE(threads);
    std::atomic<int64_t> ran{0};
    ParallelOptions options;
    options.threads = threads;
    options.progress = [](double) { return false; };
    const bool finished = parallelFor(10000, [&](int64_t begin, int64_t end) {
        ran += end - begin;
        std::this_thread::sleep_for(std::chrono::microseconds(50));
        return true;
    }, options);
    CHECK_FALSE(finished);
    CHECK(ran.load() < 10000);
    if (threads == 1) CHECK(ran.load() == 1);
}

TEST_CASE("parallelFor: a body returning false stops the loop, an exception reaches the caller", "[libgeom][parallel]") {
    const int threads = GENERATE(1, 2, 0);
    CAPTURE(threads);
    ParallelOptions options;
    options.threads = threads;
    std::atomic<int64_t> ran{0};
    CHECK_FALSE(parallelFor(10000, [&](int64_t begin, int64_t) {
        ++ran;
        std::this_thread::sleep_for(std::chrono::microseconds(50));
        return begin != 0;
    }, options));
    CHECK(ran.load() < 10000);
    CHECK_THROWS_WITH(parallelFor(100, [](int64_t begin, int64_t) -> bool {
        if (begin == 50) throw std::runtime_error("chunk 50 failed");
        return true;
    }, options), "chunk 50 failed");
    CHECK(parallelFor(0, [](int64_t, int64_t) { return false; }, options));
}
