#include "isolab/volume/SliceImage.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "isolab/geom/PngFile.h"

namespace isolab::volume {

const char* sliceAxisName(SliceAxis axis) {
    switch (axis) {
    case SliceAxis::Axial: return "axial";
    case SliceAxis::Coronal: return "coronal";
    case SliceAxis::Sagittal: return "sagittal";
    }
    return "axial";
}

Vec3d sliceAxisNormal(SliceAxis axis) {
    switch (axis) {
    case SliceAxis::Axial: return {0, 0, 1};
    case SliceAxis::Coronal: return {0, 1, 0};
    case SliceAxis::Sagittal: return {1, 0, 0};
    }
    return {0, 0, 1};
}

std::array<Vec3d, 2> sliceAxisScreen(SliceAxis axis) {
    switch (axis) {
    case SliceAxis::Axial: return {Vec3d{1, 0, 0}, Vec3d{0, 1, 0}};      // right = L, down = P
    case SliceAxis::Coronal: return {Vec3d{1, 0, 0}, Vec3d{0, 0, -1}};   // right = L, down = I
    case SliceAxis::Sagittal: return {Vec3d{0, 1, 0}, Vec3d{0, 0, -1}};  // right = P, down = I
    }
    return {Vec3d{1, 0, 0}, Vec3d{0, 1, 0}};
}

std::array<const char*, 4> sliceAxisLabels(SliceAxis axis) {
    // left, right, top, bottom
    switch (axis) {
    case SliceAxis::Axial: return {"R", "L", "A", "P"};
    case SliceAxis::Coronal: return {"R", "L", "S", "I"};
    case SliceAxis::Sagittal: return {"A", "P", "S", "I"};
    }
    return {"R", "L", "A", "P"};
}

std::array<double, 2> patientExtentAlong(const Volume& volume, const Vec3d& normal) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    const auto& d = volume.dims();
    const int64_t nz = d[2];
    for (int64_t k = 0; k < nz; ++k) {
        // In-plane corners of every slice (slices may be sheared or uneven).
        for (int c = 0; c < 4; ++c) {
            const double i = (c & 1) ? double(d[0] - 1) : 0.0, j = (c & 2) ? double(d[1] - 1) : 0.0;
            const double s = geom::dot(volume.geometry.patientFromVoxel(i, j, double(k)), normal);
            lo = std::min(lo, s);
            hi = std::max(hi, s);
        }
    }
    return {lo, hi};
}

bool voxelFromPatient(const Volume& volume, const Vec3d& p, Vec3d& voxel) {
    const VolumeGeometry& g = volume.geometry;
    const int64_t nz = volume.dims()[2];
    if (g.isAffine() || nz < 2) {
        if (g.isAffine()) {
            voxel = g.voxelFromPatient(p);
        } else {
            const Vec3d local = p - g.slicePositionsMm[0];
            voxel = Mat3d::fromColumns(g.direction.column(0) * g.spacingMm[0], g.direction.column(1) * g.spacingMm[1], g.sliceNormal()).inverse() * local;
            voxel.z = std::abs(voxel.z) < 0.5 * g.spacingMm[2] ? 0.0 : -1.0;
        }
        return voxel.z >= -1e-9 && voxel.z <= double(nz - 1) + 1e-9;
    }
    // Per-slice positions: find the pair of slices around p along the normal, then solve in-plane.
    const Vec3d n = g.sliceNormal();
    auto along = [&](int64_t k) { return geom::dot(g.slicePositionsMm[static_cast<std::size_t>(k)], n); };
    const double s = geom::dot(p, n);
    if (s < along(0) - 1e-9 || s > along(nz - 1) + 1e-9) return false;
    int64_t lo = 0, hi = nz - 1;
    while (hi - lo > 1) {
        const int64_t mid = (lo + hi) / 2;
        (along(mid) <= s ? lo : hi) = mid;
    }
    const double f = std::clamp((s - along(lo)) / (along(hi) - along(lo)), 0.0, 1.0);
    const Vec3d base = g.slicePositionsMm[static_cast<std::size_t>(lo)] +
                       (g.slicePositionsMm[static_cast<std::size_t>(hi)] - g.slicePositionsMm[static_cast<std::size_t>(lo)]) * f;
    const Vec3d d = p - base;  // lies in the slice plane up to rounding
    const Vec3d u = g.direction.column(0), v = g.direction.column(1);
    // Solve d = a·u + b·v in the plane (u, v need not be orthogonal).
    const double uu = geom::dot(u, u), uv = geom::dot(u, v), vv = geom::dot(v, v);
    const double du = geom::dot(d, u), dv = geom::dot(d, v);
    const double det = uu * vv - uv * uv;
    const double a = (du * vv - dv * uv) / det, b = (dv * uu - du * uv) / det;
    voxel = {a / g.spacingMm[0], b / g.spacingMm[1], double(lo) + f};
    return true;
}

double sampleTrilinear(const Volume& volume, const Vec3d& voxel) {
    const auto& d = volume.dims();
    const double x = voxel.x, y = voxel.y, z = voxel.z;
    const double eps = 1e-6;
    if (!(x >= -eps && y >= -eps && z >= -eps && x <= double(d[0] - 1) + eps && y <= double(d[1] - 1) + eps && z <= double(d[2] - 1) + eps))
        return std::numeric_limits<double>::quiet_NaN();
    auto base = [](double c, int64_t n, int64_t& i0, double& f) {
        c = std::clamp(c, 0.0, double(n - 1));
        i0 = std::min<int64_t>(static_cast<int64_t>(std::floor(c)), std::max<int64_t>(n - 2, 0));
        f = n > 1 ? c - double(i0) : 0.0;
    };
    int64_t i0, j0, k0;
    double fx, fy, fz;
    base(x, d[0], i0, fx);
    base(y, d[1], j0, fy);
    base(z, d[2], k0, fz);
    const int64_t i1 = std::min(i0 + 1, d[0] - 1), j1 = std::min(j0 + 1, d[1] - 1), k1 = std::min(k0 + 1, d[2] - 1);
    return volume.visit([&](const auto* p) {
        auto v = [&](int64_t i, int64_t j, int64_t k) { return static_cast<double>(p[volume.index(i, j, k)]); };
        const double c00 = v(i0, j0, k0) * (1 - fx) + v(i1, j0, k0) * fx;
        const double c10 = v(i0, j1, k0) * (1 - fx) + v(i1, j1, k0) * fx;
        const double c01 = v(i0, j0, k1) * (1 - fx) + v(i1, j0, k1) * fx;
        const double c11 = v(i0, j1, k1) * (1 - fx) + v(i1, j1, k1) * fx;
        const double c0 = c00 * (1 - fy) + c10 * fy, c1 = c01 * (1 - fy) + c11 * fy;
        return c0 * (1 - fz) + c1 * fz;
    });
}

Result<SliceImage> sliceFrame(const Volume& volume, SliceAxis axis, double positionMm, double pixelSizeMm) {
    using R = Result<SliceImage>;
    if (volume.empty()) return R::failure("no volume");
    if (pixelSizeMm <= 0) pixelSizeMm = std::min(volume.geometry.spacingMm[0], volume.geometry.spacingMm[1]);
    if (!std::isfinite(pixelSizeMm) || pixelSizeMm <= 0) return R::failure("invalid pixel size");
    const auto screen = sliceAxisScreen(axis);
    const auto xr = patientExtentAlong(volume, screen[0]);
    const auto yr = patientExtentAlong(volume, screen[1]);
    const double w = (xr[1] - xr[0]) / pixelSizeMm, h = (yr[1] - yr[0]) / pixelSizeMm;
    if (w > 16384 || h > 16384) return R::failure("the slice would be larger than 16384 pixels");
    SliceImage image;
    image.width = static_cast<int>(std::floor(w + 1e-6)) + 1;
    image.height = static_cast<int>(std::floor(h + 1e-6)) + 1;
    image.pixelSizeMm = pixelSizeMm;
    image.rightMm = screen[0];
    image.downMm = screen[1];
    image.originMm = screen[0] * xr[0] + screen[1] * yr[0] + sliceAxisNormal(axis) * positionMm;
    image.values.assign(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height), std::numeric_limits<float>::quiet_NaN());
    return image;
}

namespace {
void resliceInto(const Volume& volume, SliceImage& image) {
    // Affine grids: the voxel position is linear in the pixel position.
    const bool affine = volume.geometry.isAffine();
    Vec3d v0, vx, vy;
    if (affine) {
        v0 = volume.geometry.voxelFromPatient(image.patientAt(0, 0));
        vx = volume.geometry.voxelFromPatient(image.patientAt(1, 0)) - v0;
        vy = volume.geometry.voxelFromPatient(image.patientAt(0, 1)) - v0;
    }
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            Vec3d voxel;
            if (affine) voxel = v0 + vx * double(x) + vy * double(y);
            else if (!voxelFromPatient(volume, image.patientAt(x, y), voxel)) continue;
            image.values[static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x)] =
                static_cast<float>(sampleTrilinear(volume, voxel));
        }
    }
}
}  // namespace

Result<SliceImage> reslice(const Volume& volume, SliceAxis axis, double positionMm, double pixelSizeMm) {
    auto frame = sliceFrame(volume, axis, positionMm, pixelSizeMm);
    if (!frame) return frame;
    resliceInto(volume, *frame);
    sampleColour(volume, *frame, [](const Volume& channel, SliceImage& image) {
        std::fill(image.values.begin(), image.values.end(), std::numeric_limits<float>::quiet_NaN());
        resliceInto(channel, image);
    });
    return frame;
}

Status writeSlicePng(const SliceImage& image, double window, double level, const std::filesystem::path& path) {
    if (image.width <= 0 || image.height <= 0) return Status::failure("empty image", path.string());
    if (!(window > 0)) return Status::failure("window must be positive", path.string());
    const bool colour = !image.rgb.empty();
    const std::size_t pixels = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
    if (image.values.size() != pixels || (colour && image.rgb.size() != 3 * pixels))
        return Status::failure("slice of the wrong size", path.string());
    geom::PngImage png{image.width, image.height, colour ? 3 : 1, {}};
    png.pixels.reserve(static_cast<std::size_t>(png.channels) * pixels);
    const double lo = level - window / 2;
    const auto shade = [&](double v) { return static_cast<std::uint8_t>(std::lround(std::clamp((v - lo) / window, 0.0, 1.0) * 255.0)); };
    for (std::size_t n = 0; n < pixels; ++n) {
        const float v = image.values[n];
        if (!colour) {
            png.pixels.push_back(std::isnan(v) ? 0 : shade(double(v)));
            continue;
        }
        for (std::size_t c = 0; c < 3; ++c) png.pixels.push_back(std::isnan(v) ? 0 : shade(double(image.rgb[3 * n + c])));
    }
    return geom::writePng(png, path);
}

}  // namespace isolab::volume
