#pragma once
// The benchmarks' timer: the median of several runs of one piece of work, milliseconds (DESIGN.md,
// "Performance": the machine is shared and noisy, so medians, never one run).
#include <algorithm>
#include <chrono>
#include <functional>
#include <vector>

namespace isolab::bench {

/// The median of @p values (a copy is sorted).
inline double median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    return values[values.size() / 2];
}

/// The median wall time of @p runs runs of @p work, ms.
inline double medianMs(int runs, const std::function<void()>& work) {
    std::vector<double> ms;
    for (int r = 0; r < runs; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        work();
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    return median(std::move(ms));
}

}  // namespace isolab::bench
