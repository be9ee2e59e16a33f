#pragma once
/// @file Volume.h
/// @brief A scalar voxel volume with its patient geometry and the geometry report of its load.
/// Intensities are kept as stored (after rescale slope/intercept), never quantised.

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>

#include "isolab/geom/Result.h"
#include "isolab/volume/GeometryReport.h"
#include "isolab/volume/MemoryBudget.h"
#include "isolab/volume/VolumeGeometry.h"

namespace isolab::volume {

enum class ScalarType { UInt8, Int16, UInt16, Int32, Float32, Float64 };

std::size_t bytesPerVoxel(ScalarType type);
const char* scalarTypeName(ScalarType type);  ///< "uint8", "int16", ...

template <class T> struct ScalarTypeOf;
template <> struct ScalarTypeOf<uint8_t> { static constexpr ScalarType value = ScalarType::UInt8; };
template <> struct ScalarTypeOf<int16_t> { static constexpr ScalarType value = ScalarType::Int16; };
template <> struct ScalarTypeOf<uint16_t> { static constexpr ScalarType value = ScalarType::UInt16; };
template <> struct ScalarTypeOf<int32_t> { static constexpr ScalarType value = ScalarType::Int32; };
template <> struct ScalarTypeOf<float> { static constexpr ScalarType value = ScalarType::Float32; };
template <> struct ScalarTypeOf<double> { static constexpr ScalarType value = ScalarType::Float64; };

using Dims = std::array<int64_t, 3>;

struct ColourChannels;

class Volume {
public:
    Volume() = default;

    /// Allocates (uninitialised) storage after checking dims and the budget; fails with a message.
    static Result<Volume> allocate(const Dims& dims, ScalarType type, const MemoryBudget& budget = {});

    const Dims& dims() const { return m_dims; }
    int64_t voxelCount() const { return m_dims[0] * m_dims[1] * m_dims[2]; }
    ScalarType scalarType() const { return m_type; }
    std::size_t sizeBytes() const { return static_cast<std::size_t>(voxelCount()) * bytesPerVoxel(m_type); }
    bool empty() const { return !m_data; }

    void* data() { return m_data.get(); }
    const void* data() const { return m_data.get(); }
    template <class T> T* dataAs() { ISOLAB_CHECK(ScalarTypeOf<T>::value == m_type); return reinterpret_cast<T*>(m_data.get()); }
    template <class T> const T* dataAs() const { ISOLAB_CHECK(ScalarTypeOf<T>::value == m_type); return reinterpret_cast<const T*>(m_data.get()); }

    /// Linear index of voxel (i, j, k): i fastest.
    int64_t index(int64_t i, int64_t j, int64_t k) const { return i + m_dims[0] * (j + m_dims[1] * k); }
    /// The value of one voxel as double (slow path; algorithms use visit()).
    double value(int64_t i, int64_t j, int64_t k) const;

    /// Calls f(const T* data) with the typed voxel buffer.
    template <class F> decltype(auto) visit(F&& f) const;
    template <class F> decltype(auto) visitMutable(F&& f);

    /// Minimum and maximum, ignoring NaN; {NaN, NaN} when every voxel is NaN.
    std::array<double, 2> range() const;
    /// Number of NaN or infinite voxels (0 for integer types).
    int64_t nonFiniteCount() const;

    VolumeGeometry geometry;
    GeometryReport report;
    /// Metadata from the file (DICOM: PatientName, StudyDescription, Modality, SeriesInstanceUID...).
    std::map<std::string, std::string> metadata;

    /// Colour images (DICOM RGB, YBR and palette colour): the displayed colour of every voxel. The
    /// scalar voxels then hold its luminance (ITU-R BT.601, Y = 0.299 R + 0.587 G + 0.114 B), which
    /// window/level, probes, statistics and isosurfaces use. Null for scalar images.
    std::shared_ptr<const ColourChannels> colour;
    bool isColour() const { return colour != nullptr; }

private:
    template <class Self, class F> static decltype(auto) dispatch(Self& self, F&& f);

    Dims m_dims{0, 0, 0};
    ScalarType m_type = ScalarType::UInt8;
    std::shared_ptr<std::byte[]> m_data;  // shared: copies of a Volume share voxels (treat as immutable once loaded)
};

/// The colour of a colour volume: three uint8 volumes (red, green, blue) of the scalar volume's
/// dims, sharing its geometry.
struct ColourChannels {
    std::array<Volume, 3> rgb;
    std::string photometric;  ///< as stored: "RGB", "YBR_FULL", "YBR_FULL_422", "PALETTE COLOR", ...
    int storedBits = 8;       ///< bits a sample in the file (16-bit samples are shown by their top 8 bits)
};

template <class Self, class F>
decltype(auto) Volume::dispatch(Self& self, F&& f) {
    switch (self.m_type) {
    case ScalarType::UInt8: return f(self.template dataAs<uint8_t>());
    case ScalarType::Int16: return f(self.template dataAs<int16_t>());
    case ScalarType::UInt16: return f(self.template dataAs<uint16_t>());
    case ScalarType::Int32: return f(self.template dataAs<int32_t>());
    case ScalarType::Float32: return f(self.template dataAs<float>());
    case ScalarType::Float64: return f(self.template dataAs<double>());
    }
    ISOLAB_CHECK(false);
    return f(self.template dataAs<uint8_t>());
}
template <class F>
decltype(auto) Volume::visit(F&& f) const { return dispatch(*this, std::forward<F>(f)); }
template <class F>
decltype(auto) Volume::visitMutable(F&& f) { return dispatch(*this, std::forward<F>(f)); }

}  // namespace isolab::volume
