#include "isolab/volume/VolumeGeometry.h"

#include <algorithm>
#include <cmath>

namespace isolab::volume {

Vec3d VolumeGeometry::sliceNormal() const {
    return geom::normalized(geom::cross(direction.column(0), direction.column(1)));
}

double VolumeGeometry::tiltDegrees() const {
    Vec3d step = direction.column(2);
    if (!slicePositionsMm.empty() && slicePositionsMm.size() > 1)
        step = slicePositionsMm.back() - slicePositionsMm.front();
    const Vec3d n = sliceNormal();
    const double c = std::clamp(std::abs(geom::dot(geom::normalized(step), n)), 0.0, 1.0);
    return geom::degreesFromRadians(std::acos(c));
}

Vec3d VolumeGeometry::slicePosition(int64_t k, int64_t sliceCount) const {
    if (!slicePositionsMm.empty() && static_cast<int64_t>(slicePositionsMm.size()) == sliceCount && k >= 0 && k < sliceCount)
        return slicePositionsMm[static_cast<std::size_t>(k)];
    return originMm + direction.column(2) * (static_cast<double>(k) * spacingMm[2]);
}

Vec3d VolumeGeometry::patientFromVoxel(double i, double j, double k) const {
    const Vec3d inPlane = direction.column(0) * (i * spacingMm[0]) + direction.column(1) * (j * spacingMm[1]);
    if (slicePositionsMm.empty()) return originMm + inPlane + direction.column(2) * (k * spacingMm[2]);
    const auto n = static_cast<int64_t>(slicePositionsMm.size());
    if (n == 1) return slicePositionsMm[0] + inPlane;
    const double kc = std::clamp(k, 0.0, static_cast<double>(n - 1));
    const auto k0 = std::min<int64_t>(static_cast<int64_t>(std::floor(kc)), n - 2);
    const double f = kc - static_cast<double>(k0);
    const Vec3d& a = slicePositionsMm[static_cast<std::size_t>(k0)];
    const Vec3d& b = slicePositionsMm[static_cast<std::size_t>(k0 + 1)];
    return a + (b - a) * f + inPlane;
}

Mat3d VolumeGeometry::jacobian(int64_t k, int64_t sliceCount) const {
    Vec3d dk = direction.column(2) * spacingMm[2];
    if (!slicePositionsMm.empty() && static_cast<int64_t>(slicePositionsMm.size()) == sliceCount && sliceCount > 1) {
        const int64_t k0 = std::max<int64_t>(k - 1, 0), k1 = std::min<int64_t>(k + 1, sliceCount - 1);
        dk = (slicePositionsMm[static_cast<std::size_t>(k1)] - slicePositionsMm[static_cast<std::size_t>(k0)]) / static_cast<double>(k1 - k0);
    }
    return Mat3d::fromColumns(direction.column(0) * spacingMm[0], direction.column(1) * spacingMm[1], dk);
}

Vec3d VolumeGeometry::voxelFromPatient(const Vec3d& patientMm) const {
    const Mat3d m = Mat3d::fromColumns(direction.column(0) * spacingMm[0], direction.column(1) * spacingMm[1],
                                       direction.column(2) * spacingMm[2]);
    return m.inverse() * (patientMm - originMm);
}

}  // namespace isolab::volume
