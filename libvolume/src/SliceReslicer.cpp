#include "isolab/volume/SliceReslicer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "isolab/geom/Parallel.h"

namespace isolab::volume {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

/// One row of trilinear samples at voxel positions start + x·step (the rules of sampleTrilinear:
/// NaN beyond 1e-6 voxel outside, the last cell used for the far faces).
template <class T>
void sampleRowAffine(const T* data, const Dims& d, Vec3d start, const Vec3d& step, int width, float* out) {
    const double eps = 1e-6;
    const double nx = double(d[0] - 1), ny = double(d[1] - 1), nz = double(d[2] - 1);
    const int64_t sx = 1, sy = d[0], sz = d[0] * d[1];
    const int64_t mx = std::max<int64_t>(d[0] - 2, 0), my = std::max<int64_t>(d[1] - 2, 0), mz = std::max<int64_t>(d[2] - 2, 0);
    const int64_t ox = d[0] > 1 ? sx : 0, oy = d[1] > 1 ? sy : 0, oz = d[2] > 1 ? sz : 0;
    // Planes of constant k (axial through voxel centres): bilinear in one slice.
    const bool flatZ = step.z == 0.0;
    for (int x = 0; x < width; ++x) {
        const double cx = start.x + step.x * x, cy = start.y + step.y * x, cz = start.z + (flatZ ? 0.0 : step.z * x);
        if (!(cx >= -eps && cy >= -eps && cz >= -eps && cx <= nx + eps && cy <= ny + eps && cz <= nz + eps)) {
            out[x] = kNaN;
            continue;
        }
        const double px = std::clamp(cx, 0.0, nx), py = std::clamp(cy, 0.0, ny), pz = std::clamp(cz, 0.0, nz);
        const int64_t i = std::min<int64_t>(static_cast<int64_t>(px), mx);
        const int64_t j = std::min<int64_t>(static_cast<int64_t>(py), my);
        const int64_t k = std::min<int64_t>(static_cast<int64_t>(pz), mz);
        const double fx = d[0] > 1 ? px - double(i) : 0.0, fy = d[1] > 1 ? py - double(j) : 0.0, fz = d[2] > 1 ? pz - double(k) : 0.0;
        const T* p = data + i + sy * j + sz * k;
        const double c00 = double(p[0]) + fx * (double(p[ox]) - double(p[0]));
        const double c10 = double(p[oy]) + fx * (double(p[oy + ox]) - double(p[oy]));
        const double c0 = c00 + fy * (c10 - c00);
        if (fz == 0.0) {
            out[x] = static_cast<float>(c0);
            continue;
        }
        const T* q = p + oz;
        const double c01 = double(q[0]) + fx * (double(q[ox]) - double(q[0]));
        const double c11 = double(q[oy]) + fx * (double(q[oy + ox]) - double(q[oy]));
        const double c1 = c01 + fy * (c11 - c01);
        out[x] = static_cast<float>(c0 + fz * (c1 - c0));
    }
}

/// Where each output column falls along the row's voxel axis: the same for every row of a slice, so
/// computed once. Columns in [first, last) are inside; index/weight give the linear interpolation
/// between line[index] and line[index + 1]. identity: the columns are the voxels first.. (a copy).
struct ColumnMap {
    int first = 0, last = 0;
    std::vector<int32_t> index;
    std::vector<float> weight;
    bool identity = false;
    int64_t identityOffset = 0;  ///< voxel of column `first` when identity
};

ColumnMap columnMap(double s0, double stepA, int64_t n, int width) {
    const double eps = 1e-6;
    const double na = double(n - 1);
    ColumnMap m;
    m.index.assign(static_cast<std::size_t>(width), 0);
    m.weight.assign(static_cast<std::size_t>(width), 0.0f);
    m.first = width;
    m.last = 0;
    bool identity = std::abs(stepA - 1.0) < 1e-12 && std::abs(s0 - std::round(s0)) < 1e-9;
    for (int x = 0; x < width; ++x) {
        const double ca = s0 + stepA * x;
        if (!(ca >= -eps && ca <= na + eps)) continue;
        m.first = std::min(m.first, x);
        m.last = std::max(m.last, x + 1);
        const double pa = std::clamp(ca, 0.0, na);
        const auto i = static_cast<int32_t>(pa);
        m.index[static_cast<std::size_t>(x)] = i;
        m.weight[static_cast<std::size_t>(x)] = static_cast<float>(pa - double(i));
    }
    if (m.first >= m.last) {
        m.first = m.last = 0;
        return m;
    }
    // Inside columns are contiguous (the coordinate is linear in x).
    if (identity) {
        m.identity = true;
        m.identityOffset = static_cast<int64_t>(std::llround(s0)) + m.first;
    }
    return m;
}

/// Rows that run along one voxel axis (a) with the other two coordinates constant (patient planes of
/// axis-aligned grids): the voxel lines around the row are blended once into `line` (bilinear in
/// b, c; fewer taps when the row lies on voxel centres), then each pixel is a linear interpolation
/// along a at the precomputed columns, or a straight copy when the columns are the voxels.
template <class T>
void sampleRowAlongAxis(const T* data, const Dims& d, const Vec3d& start, int a, const ColumnMap& columns, int width, float* out,
                        std::vector<float>& line) {
    const double eps = 1e-6;
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    const int64_t stride[3] = {1, d[0], d[0] * d[1]};
    const double cb = start[b], cc = start[c];
    const double nb = double(d[static_cast<std::size_t>(b)] - 1), nc = double(d[static_cast<std::size_t>(c)] - 1);
    if (!(cb >= -eps && cc >= -eps && cb <= nb + eps && cc <= nc + eps) || columns.first >= columns.last) {
        std::fill(out, out + width, kNaN);
        return;
    }
    auto cell = [](double coord, int64_t n, int64_t& i0, float& f) {
        coord = std::clamp(coord, 0.0, double(n - 1));
        i0 = std::min<int64_t>(static_cast<int64_t>(coord), std::max<int64_t>(n - 2, 0));
        f = n > 1 ? static_cast<float>(coord - double(i0)) : 0.0f;
        // On a voxel centre (up to rounding): one tap, not two.
        if (f < 1e-7f) f = 0.0f;
    };
    int64_t b0, c0;
    float fb, fc;
    cell(cb, d[static_cast<std::size_t>(b)], b0, fb);
    cell(cc, d[static_cast<std::size_t>(c)], c0, fc);
    const int64_t ob = d[static_cast<std::size_t>(b)] > 1 ? stride[b] : 0, oc = d[static_cast<std::size_t>(c)] > 1 ? stride[c] : 0;
    const int64_t n = d[static_cast<std::size_t>(a)], sa = stride[a];
    const T* p = data + b0 * stride[b] + c0 * stride[c];
    const float wb0 = 1 - fb, wc0 = 1 - fc;
    std::fill(out, out + columns.first, kNaN);
    std::fill(out + columns.last, out + width, kNaN);

    // Only the voxels the columns touch are blended.
    const int64_t lo = columns.identity ? columns.identityOffset : columns.index[static_cast<std::size_t>(columns.first)];
    const int64_t hiIndex = columns.identity ? columns.identityOffset + (columns.last - columns.first - 1)
                                             : columns.index[static_cast<std::size_t>(columns.last - 1)];
    const int64_t i0 = std::max<int64_t>(0, std::min(lo, hiIndex)), i1 = std::min<int64_t>(n - 1, std::max(lo, hiIndex) + 1);
    if (columns.identity && fb == 0.0f && fc == 0.0f && sa == 1) {
        // The output row is a voxel row: convert it.
        const T* q = p + columns.identityOffset;
        for (int x = columns.first; x < columns.last; ++x) out[x] = static_cast<float>(*q++);
        return;
    }
    line.resize(static_cast<std::size_t>(n) + 1);
    float* l = line.data();
    if (fb == 0.0f && fc == 0.0f) {
        for (int64_t i = i0; i <= i1; ++i) l[i] = static_cast<float>(p[i * sa]);
    } else if (fc == 0.0f) {
        for (int64_t i = i0; i <= i1; ++i) {
            const T* q = p + i * sa;
            l[i] = wb0 * float(q[0]) + fb * float(q[ob]);
        }
    } else if (fb == 0.0f) {
        for (int64_t i = i0; i <= i1; ++i) {
            const T* q = p + i * sa;
            l[i] = wc0 * float(q[0]) + fc * float(q[oc]);
        }
    } else {
        for (int64_t i = i0; i <= i1; ++i) {
            const T* q = p + i * sa;
            const float v0 = wb0 * float(q[0]) + fb * float(q[ob]);
            const float v1 = wb0 * float(q[oc]) + fb * float(q[oc + ob]);
            l[i] = wc0 * v0 + fc * v1;
        }
    }
    l[i1 + 1] = l[i1];
    if (columns.identity) {
        std::copy(l + columns.identityOffset, l + columns.identityOffset + (columns.last - columns.first), out + columns.first);
        return;
    }
    const int32_t* index = columns.index.data();
    const float* weight = columns.weight.data();
    for (int x = columns.first; x < columns.last; ++x) {
        const float* v = l + index[x];
        out[x] = v[0] + weight[x] * (v[1] - v[0]);
    }
}

/// Workers for an image of `rows` rows: the `threads` option (0: every core), at most 8 and one
/// per 16 rows.
int threadCount(int requested, int rows) {
    const int n = std::min(geom::workerCount(requested), 8);
    return std::max(1, std::min(n, rows / 16));
}

/// Calls band(y0, y1) on bands of 16 rows covering [0, height) from up to `workers` workers
/// (geom::parallelFor, oneTBB); each band writes its own rows.
template <class BandFn>
void forRowBands(int height, int workers, BandFn&& band) {
    geom::ParallelOptions parallel;
    parallel.threads = workers;
    parallel.grain = 16;
    geom::parallelFor(height, [&](int64_t y0, int64_t y1) {
        band(static_cast<int>(y0), static_cast<int>(y1));
        return true;
    }, parallel);
}

template <class RowFn>
void forRows(int height, int threads, RowFn&& row) {
    forRowBands(height, threadCount(threads, height), [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) row(y);
    });
}

}  // namespace

namespace {
void sampleScalar(const Volume& volume, SliceImage& image, int threads);
}  // namespace

void sampleSlice(const Volume& volume, SliceImage& image, int threads) {
    sampleScalar(volume, image, threads);
    sampleColour(volume, image, [threads](const Volume& channel, SliceImage& c) { sampleScalar(channel, c, threads); });
}

namespace {
void sampleScalar(const Volume& volume, SliceImage& image, int threads) {
    const auto w = static_cast<std::size_t>(std::max(0, image.width));
    const std::size_t count = w * static_cast<std::size_t>(std::max(0, image.height));
    const auto& g = volume.geometry;
    if (volume.empty() || w == 0 || !g.isAffine()) {
        image.values.assign(count, kNaN);
        if (volume.empty() || w == 0) return;
    } else {
        // The affine paths write every pixel (NaN outside): no fill first.
        image.values.resize(count);
    }
    if (g.isAffine()) {
        const Vec3d v0 = g.voxelFromPatient(image.patientAt(0, 0));
        const Vec3d vx = g.voxelFromPatient(image.patientAt(1, 0)) - v0;
        const Vec3d vy = g.voxelFromPatient(image.patientAt(0, 1)) - v0;
        Vec3d step = vx;
        // Rounding noise must not turn a constant-k row into a trilinear one.
        if (std::abs(step.z) < 1e-12) step.z = 0;
        // Rows along one voxel axis (the patient planes of axis-aligned grids).
        int alongAxis = -1;
        for (int a = 0; a < 3; ++a) {
            const int b = (a + 1) % 3, c = (a + 2) % 3;
            if (std::abs(step[b]) < 1e-12 && std::abs(step[c]) < 1e-12 && std::abs(vy[a]) < 1e-12) alongAxis = a;
        }
        if (alongAxis >= 0) {
            const ColumnMap columns = columnMap(v0[alongAxis], step[alongAxis], volume.dims()[static_cast<std::size_t>(alongAxis)], image.width);
            volume.visit([&](const auto* data) {
                // About 1 ns a pixel on one core. The bands run on the TBB pool (no thread start),
                // so from 128 Ki pixels on a second worker pays: a 512² slice takes two.
                constexpr std::size_t kPixelsPerThread = std::size_t(1) << 17;
                const int n = std::min(threadCount(threads, image.height), static_cast<int>(std::max<std::size_t>(1, count / kPixelsPerThread)));
                forRowBands(image.height, n, [&](int y0, int y1) {
                    std::vector<float> line;  // the band's scratch row
                    for (int y = y0; y < y1; ++y)
                        sampleRowAlongAxis(data, volume.dims(), v0 + vy * double(y), alongAxis, columns, image.width,
                                           image.values.data() + w * static_cast<std::size_t>(y), line);
                });
            });
            return;
        }
        volume.visit([&](const auto* data) {
            forRows(image.height, threads, [&](int y) {
                Vec3d start = v0 + vy * double(y);
                if (step.z == 0.0) {
                    const double r = std::round(start.z);
                    if (std::abs(start.z - r) < 1e-9) start.z = r;
                }
                sampleRowAffine(data, volume.dims(), start, step, image.width, image.values.data() + w * static_cast<std::size_t>(y));
            });
        });
        return;
    }
    forRows(image.height, threads, [&](int y) {
        float* out = image.values.data() + w * static_cast<std::size_t>(y);
        for (int x = 0; x < image.width; ++x) {
            Vec3d voxel;
            if (voxelFromPatient(volume, image.patientAt(x, y), voxel)) out[x] = static_cast<float>(sampleTrilinear(volume, voxel));
        }
    });
}
}  // namespace

Result<SliceImage> resliceFast(const Volume& volume, SliceAxis axis, double positionMm, double pixelSizeMm, int threads) {
    // The same frame as reslice(), sampled row by row on several threads.
    auto frame = sliceFrame(volume, axis, positionMm, pixelSizeMm);
    if (!frame) return frame;
    SliceImage& image = *frame;
    sampleSlice(volume, image, threads);
    return frame;
}

Result<SliceImage> resliceOblique(const Volume& volume, const Vec3d& centreMm, const Vec3d& rightDir, const Vec3d& downDir,
                                  double pixelSizeMm, int width, int height, int threads) {
    using R = Result<SliceImage>;
    if (volume.empty()) return R::failure("no volume");
    if (!(pixelSizeMm > 0) || !std::isfinite(pixelSizeMm)) return R::failure("invalid pixel size");
    if (width <= 0 || height <= 0 || width > 16384 || height > 16384) return R::failure("invalid slice size");
    const double rn = geom::norm(rightDir), dn = geom::norm(downDir);
    if (!(rn > 0) || !(dn > 0)) return R::failure("zero plane direction");
    const Vec3d right = rightDir / rn;
    // Square pixels: down is made orthogonal to right (Gram-Schmidt).
    const Vec3d downOrtho = downDir / dn - right * geom::dot(right, downDir / dn);
    if (geom::norm(downOrtho) < 1e-6) return R::failure("the plane directions are parallel");
    const Vec3d down = downOrtho / geom::norm(downOrtho);
    SliceImage image;
    image.width = width;
    image.height = height;
    image.pixelSizeMm = pixelSizeMm;
    image.rightMm = right;
    image.downMm = down;
    image.originMm = centreMm - right * (0.5 * (width - 1) * pixelSizeMm) - down * (0.5 * (height - 1) * pixelSizeMm);
    sampleSlice(volume, image, threads);
    return image;
}

}  // namespace isolab::volume
