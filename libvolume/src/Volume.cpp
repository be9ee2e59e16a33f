#include "isolab/volume/Volume.h"

#include <cmath>
#include <limits>
#include <new>

namespace isolab::volume {

std::size_t bytesPerVoxel(ScalarType type) {
    switch (type) {
    case ScalarType::UInt8: return 1;
    case ScalarType::Int16:
    case ScalarType::UInt16: return 2;
    case ScalarType::Int32:
    case ScalarType::Float32: return 4;
    case ScalarType::Float64: return 8;
    }
    return 1;
}

const char* scalarTypeName(ScalarType type) {
    switch (type) {
    case ScalarType::UInt8: return "uint8";
    case ScalarType::Int16: return "int16";
    case ScalarType::UInt16: return "uint16";
    case ScalarType::Int32: return "int32";
    case ScalarType::Float32: return "float32";
    case ScalarType::Float64: return "float64";
    }
    return "unknown";
}

Result<Volume> Volume::allocate(const Dims& dims, ScalarType type, const MemoryBudget& budget) {
    const std::string dimsText = std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" + std::to_string(dims[2]);
    for (int a = 0; a < 3; ++a) {
        if (dims[a] <= 0) return Result<Volume>::failure("dims " + dimsText + " are invalid (each must be at least 1)");
    }
    // Overflow-safe voxel count.
    uint64_t count = 1;
    for (int a = 0; a < 3; ++a) {
        const auto d = static_cast<uint64_t>(dims[a]);
        if (count > std::numeric_limits<uint64_t>::max() / d)
            return Result<Volume>::failure("dims " + dimsText + " are too large to address");
        count *= d;
    }
    if (auto ok = budget.check(count, bytesPerVoxel(type), "dims " + dimsText + " " + scalarTypeName(type)); !ok)
        return Result<Volume>::failureFrom(ok);
    Volume v;
    v.m_dims = dims;
    v.m_type = type;
    try {
        v.m_data = std::shared_ptr<std::byte[]>(new std::byte[count * bytesPerVoxel(type)]);
    } catch (const std::bad_alloc&) {
        return Result<Volume>::failure("dims " + dimsText + ": out of memory allocating " + formatBytes(count * bytesPerVoxel(type)));
    }
    // Default geometry: unit spacing, identity direction, origin 0.
    v.geometry = VolumeGeometry{};
    return v;
}

double Volume::value(int64_t i, int64_t j, int64_t k) const {
    const int64_t n = index(i, j, k);
    return visit([n](const auto* p) { return static_cast<double>(p[n]); });
}

std::array<double, 2> Volume::range() const {
    return visit([this](const auto* p) {
        using T = std::remove_cv_t<std::remove_pointer_t<decltype(p)>>;
        const int64_t n = voxelCount();
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        if constexpr (std::is_floating_point_v<T>) {
            for (int64_t i = 0; i < n; ++i) {
                const T v = p[i];
                if (!std::isfinite(v)) continue;
                if (v < lo) lo = v;
                if (v > hi) hi = v;
            }
        } else {
            T tlo = std::numeric_limits<T>::max(), thi = std::numeric_limits<T>::lowest();
            for (int64_t i = 0; i < n; ++i) {
                const T v = p[i];
                tlo = v < tlo ? v : tlo;
                thi = v > thi ? v : thi;
            }
            if (n > 0) { lo = tlo; hi = thi; }
        }
        if (lo > hi) return std::array<double, 2>{std::nan(""), std::nan("")};
        return std::array<double, 2>{lo, hi};
    });
}

int64_t Volume::nonFiniteCount() const {
    return visit([this](const auto* p) -> int64_t {
        using T = std::remove_cv_t<std::remove_pointer_t<decltype(p)>>;
        if constexpr (std::is_floating_point_v<T>) {
            int64_t count = 0;
            const int64_t n = voxelCount();
            for (int64_t i = 0; i < n; ++i) count += std::isfinite(p[i]) ? 0 : 1;
            return count;
        } else {
            return 0;
        }
    });
}

}  // namespace isolab::volume
