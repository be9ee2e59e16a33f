#pragma once
// Helpers shared by the test executables: temporary folders and analytic volumes built in the
// test itself (independent of data-synth, so a data-synth bug cannot hide a libvolume bug).
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>
#include <string>
#include <unistd.h>

#include "TempDir.h"
#include "isolab/volume/Volume.h"

namespace isolab::test {

/// The whole file as text ("" when it cannot be read).
inline std::string readText(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

inline void writeBytes(const std::filesystem::path& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline std::string randomBytes(std::size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::string s(n, '\0');
    for (auto& c : s) c = static_cast<char>(rng() & 0xff);
    return s;
}

/// A zeroed volume of @p dims samples of @p type, @p spacingMm apart, its first voxel at
/// @p originMm (LPS mm, identity directions); the test fails if it cannot be allocated.
inline volume::Volume allocatedVolume(const volume::Dims& dims, volume::ScalarType type, const std::array<double, 3>& spacingMm,
                                      const geom::Vec3d& originMm) {
    auto allocated = volume::Volume::allocate(dims, type);
    REQUIRE(allocated);
    auto v = std::move(*allocated);
    v.geometry.spacingMm = spacingMm;
    v.geometry.originMm = originMm;
    return v;
}

/// Fills every voxel with f(patient position of the voxel centre).
template <class T>
void fillFromPatient(volume::Volume& v, const std::function<double(const geom::Vec3d&)>& f) {
    T* data = v.dataAs<T>();
    const auto& d = v.dims();
    for (int64_t k = 0; k < d[2]; ++k)
        for (int64_t j = 0; j < d[1]; ++j)
            for (int64_t i = 0; i < d[0]; ++i) {
                double value = f(v.geometry.patientFromVoxel(double(i), double(j), double(k)));
                if constexpr (std::is_integral_v<T>) value = std::round(value);
                data[v.index(i, j, k)] = static_cast<T>(value);
            }
}

/// A smooth-edged sphere (inside 1000, outside 0, level 500 on the analytic surface) sampled at the
/// voxels' true positions: a linear ramp of half-width `rampMm` across the surface.
inline double smoothSphere(const geom::Vec3d& p, const geom::Vec3d& centre, double radius, double rampMm) {
    const double d = geom::norm(p - centre) - radius;
    return 1000.0 * std::clamp(0.5 - d / (2.0 * rampMm), 0.0, 1.0);
}

}  // namespace isolab::test
