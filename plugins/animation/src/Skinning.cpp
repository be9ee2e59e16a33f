// Automatic skin weights (distance, heat diffusion) and the LBS and DQS deformers (Skinning.h).
#include "Skinning.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include "Quaternion.h"
#include "isolab/geom/Parallel.h"

namespace isolab::animation {

namespace {

using geom::Point3;
using geom::Vector3;

double segmentDistance(const Point3& p, const BoneSegment& bone) {
    const Vector3 d = bone.to - bone.from, w = p - bone.from;
    const double t = std::clamp(dot(w, d) / dot(d, d), 0.0, 1.0);
    return length(w - d * t);
}

/// The vertex's four largest weights so far, kept sorted (largest first).
struct TopWeights {
    std::array<std::uint32_t, kMaxInfluences> bones{};
    std::array<double, kMaxInfluences> weights{};
    void offer(std::uint32_t bone, double weight, int slots) {
        if (!(weight > weights[static_cast<std::size_t>(slots - 1)])) return;
        int i = slots - 1;
        while (i > 0 && weights[static_cast<std::size_t>(i - 1)] < weight) {
            weights[static_cast<std::size_t>(i)] = weights[static_cast<std::size_t>(i - 1)];
            bones[static_cast<std::size_t>(i)] = bones[static_cast<std::size_t>(i - 1)];
            --i;
        }
        weights[static_cast<std::size_t>(i)] = weight;
        bones[static_cast<std::size_t>(i)] = bone;
    }
};

/// Writes the vertex's weights normalised to sum 1 (the nearest bone alone when all vanished).
void store(SkinBinding& binding, std::size_t v, const TopWeights& top, std::uint32_t nearest) {
    double sum = 0;
    for (double w : top.weights) sum += w;
    for (int i = 0; i < kMaxInfluences; ++i) {
        const auto s = static_cast<std::size_t>(i);
        binding.bones[v][s] = top.bones[s];
        binding.weights[v][s] = sum > 0 ? static_cast<float>(top.weights[s] / sum) : 0.0f;
    }
    if (!(sum > 0)) {
        binding.bones[v] = {nearest, 0, 0, 0};
        binding.weights[v] = {1, 0, 0, 0};
    }
}

Point3 positionOf(const geom::TriangleMesh& mesh, std::size_t v) {
    const auto& p = mesh.positions[v];
    return {p[0], p[1], p[2]};
}

/// The cotangent of the angle at @p a in triangle (a, b, c), clamped at 0 (an obtuse angle's
/// negative weight would make the system indefinite).
double cotangentAt(const Point3& a, const Point3& b, const Point3& c) {
    const Vector3 u = b - a, w = c - a;
    const double s = length(cross(u, w));
    return s > 0 ? std::max(0.0, dot(u, w) / s) : 0.0;
}

Status heatWeights(const geom::TriangleMesh& mesh, std::span<const BoneSegment> bones, const WeightOptions& options,
                   const std::vector<double>& nearestDistance, const std::vector<std::uint32_t>& nearest, SkinBinding& binding) {
    const std::size_t n = mesh.vertexCount();
    // The system's size: 7 entries per row on average, and a factor with fill; refuse beyond the budget.
    const double estimate = static_cast<double>(n) * (7 * 12 + 40 * 12 + 8 * 4);
    if (options.maxMemoryBytes > 0 && estimate > static_cast<double>(options.maxMemoryBytes))
        return Status::failure("heat weights of " + std::to_string(n) + " vertices need about " + std::to_string(static_cast<long long>(estimate / 1048576)) +
                               " MiB, over the memory budget: use distance weights or a coarser mesh");
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(mesh.triangleCount() * 9 + n);
    std::vector<double> mass(n, 0.0), diagonal(n, 0.0);
    double totalArea = 0;
    for (const auto& t : mesh.triangles) {
        const Point3 p[3] = {positionOf(mesh, t[0]), positionOf(mesh, t[1]), positionOf(mesh, t[2])};
        const double area = 0.5 * length(cross(p[1] - p[0], p[2] - p[0]));
        totalArea += area;
        for (int c = 0; c < 3; ++c) {
            mass[t[static_cast<std::size_t>(c)]] += area / 3;
            // The edge opposite corner c gets half its cotangent.
            const std::uint32_t i = t[static_cast<std::size_t>((c + 1) % 3)], j = t[static_cast<std::size_t>((c + 2) % 3)];
            const double w = 0.5 * cotangentAt(p[c], p[(c + 1) % 3], p[(c + 2) % 3]);
            entries.emplace_back(i, j, -w);
            entries.emplace_back(j, i, -w);
            diagonal[i] += w;
            diagonal[j] += w;
        }
    }
    const double fallbackMass = mesh.triangleCount() > 0 ? totalArea / (3.0 * static_cast<double>(n)) : 1.0;
    std::vector<double> heat(n);
    for (std::size_t v = 0; v < n; ++v) {
        if (!(mass[v] > 0)) mass[v] = fallbackMass;  // a vertex on no triangle takes its nearest bone
        const double d = std::max(nearestDistance[v], 1e-9);
        heat[v] = mass[v] / (d * d);
        entries.emplace_back(v, v, diagonal[v] + heat[v]);
    }
    Eigen::SparseMatrix<double> a(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    a.setFromTriplets(entries.begin(), entries.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
    solver.compute(a);
    if (solver.info() != Eigen::Success) return Status::failure("heat weights: the mesh's Laplacian could not be factorised; use distance weights");
    const auto tied = [&](std::size_t v, std::uint32_t b) {
        const double d = segmentDistance(positionOf(mesh, v), bones[b]);
        return d <= nearestDistance[v] * (1 + 1e-9) + 1e-12;
    };
    std::vector<double> ties(n, 0.0);
    for (std::size_t v = 0; v < n; ++v)
        for (std::uint32_t b = 0; b < bones.size(); ++b) ties[v] += tied(v, b) ? 1 : 0;
    std::vector<TopWeights> top(n);
    Eigen::VectorXd rhs(static_cast<Eigen::Index>(n));
    for (std::uint32_t b = 0; b < bones.size(); ++b) {
        // p_j: 1 where bone j is the nearest, shared equally where several are (a vertex over a joint).
        for (std::size_t v = 0; v < n; ++v) rhs[static_cast<Eigen::Index>(v)] = tied(v, b) ? heat[v] / ties[v] : 0.0;
        const Eigen::VectorXd w = solver.solve(rhs);
        for (std::size_t v = 0; v < n; ++v) {
            const double value = w[static_cast<Eigen::Index>(v)];
            if (!std::isfinite(value)) return Status::failure("heat weights: the solve gave non-finite weights; use distance weights");
            top[v].offer(b, std::min(1.0, value), options.maxInfluences);
        }
    }
    for (std::size_t v = 0; v < n; ++v) store(binding, v, top[v], nearest[v]);
    return Ok{};
}

// Unit dual quaternions (real, dual; each w, x, y, z) for DQS.
using Quat = std::array<double, 4>;

struct DualQuat {
    Quat real, dual;
};

/// Whether the linear part is a rotation (orthonormal, det +1) within @p tolerance.
bool isRotation(const geom::Mat3d& m, double tolerance) {
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double d = 0;
            for (int k = 0; k < 3; ++k) d += m(k, i) * m(k, j);
            if (std::abs(d - (i == j ? 1.0 : 0.0)) > tolerance) return false;
        }
    return m.determinant() > 0;
}

DualQuat dualOf(const geom::Transform& t) {
    const Quaternion r = Quaternion::fromRotationMatrix(t.linear());
    const auto& m = t.matrix();
    const Quaternion d = Quaternion{0, m(0, 3), m(1, 3), m(2, 3)} * r;  // dual part: t r / 2
    return {{r.w, r.x, r.y, r.z}, {d.w / 2, d.x / 2, d.y / 2, d.z / 2}};
}

struct Affine {  // a row-major 3x4 matrix
    std::array<double, 12> m{};
};

Affine affineOf(const geom::Transform& t) {
    Affine a;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 4; ++j) a.m[static_cast<std::size_t>(i * 4 + j)] = t.matrix()(i, j);
    return a;
}

}  // namespace

Result<SkinBinding> automaticWeights(const geom::TriangleMesh& mesh, std::span<const BoneSegment> bones, const WeightOptions& options) {
    using R = Result<SkinBinding>;
    const std::size_t n = mesh.vertexCount();
    if (n == 0) return R::failure("skin weights: the mesh has no vertices");
    if (bones.empty()) return R::failure("skin weights: the skeleton has no bones");
    if (options.maxInfluences < 1 || options.maxInfluences > kMaxInfluences)
        return R::failure("skin weights: influences per vertex must lie in 1.." + std::to_string(kMaxInfluences));
    if (!(options.falloff > 0) || !std::isfinite(options.falloff)) return R::failure("skin weights: the distance falloff must be a positive number");
    for (std::size_t b = 0; b < bones.size(); ++b) {
        const Vector3 d = bones[b].to - bones[b].from;
        if (!std::isfinite(dot(d, d)) || !std::isfinite(bones[b].from.x + bones[b].from.y + bones[b].from.z))
            return R::failure("skin weights: bone " + std::to_string(b) + " has a non-finite position");
        if (!(dot(d, d) > 0)) return R::failure("skin weights: bone " + std::to_string(b) + " has zero length");
    }
    for (const auto& p : mesh.positions)
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) return R::failure("skin weights: the mesh has a non-finite position");
    for (const auto& t : mesh.triangles)
        if (t[0] >= n || t[1] >= n || t[2] >= n) return R::failure("skin weights: a triangle names a vertex the mesh does not have");

    SkinBinding binding;
    binding.boneCount = bones.size();
    binding.bones.assign(n, {});
    binding.weights.assign(n, {});
    std::vector<double> nearestDistance(n, std::numeric_limits<double>::infinity());
    std::vector<std::uint32_t> nearest(n, 0);
    for (std::size_t v = 0; v < n; ++v) {
        const Point3 p = positionOf(mesh, v);
        TopWeights top;
        for (std::uint32_t b = 0; b < bones.size(); ++b) {
            const double d = segmentDistance(p, bones[b]);
            if (d < nearestDistance[v]) nearestDistance[v] = d, nearest[v] = b;
            if (options.method == WeightMethod::Distance) top.offer(b, 1 / std::pow(std::max(d, 1e-9), options.falloff), options.maxInfluences);
        }
        if (options.method == WeightMethod::Distance) store(binding, v, top, nearest[v]);
    }
    if (options.method == WeightMethod::Heat)
        if (auto ok = heatWeights(mesh, bones, options, nearestDistance, nearest, binding); !ok) return R::failureFrom(ok);
    return binding;
}

Status checkBinding(const SkinBinding& binding, std::size_t vertexCount) {
    if (binding.bones.size() != vertexCount || binding.weights.size() != vertexCount)
        return Status::failure("the skin binding has " + std::to_string(binding.weights.size()) + " vertices, the mesh " + std::to_string(vertexCount));
    for (std::size_t v = 0; v < vertexCount; ++v) {
        double sum = 0;
        for (int i = 0; i < kMaxInfluences; ++i) {
            const auto s = static_cast<std::size_t>(i);
            const float w = binding.weights[v][s];
            if (!std::isfinite(w) || w < 0) return Status::failure("the skin binding's vertex " + std::to_string(v) + " has a negative or non-finite weight");
            if (w > 0 && binding.bones[v][s] >= binding.boneCount)
                return Status::failure("the skin binding's vertex " + std::to_string(v) + " names bone " + std::to_string(binding.bones[v][s]) + " of " +
                                       std::to_string(binding.boneCount));
            sum += w;
        }
        if (std::abs(sum - 1) > 1e-4) return Status::failure("the skin binding's vertex " + std::to_string(v) + " has weights summing to " + std::to_string(sum));
    }
    return Ok{};
}

Result<std::vector<geom::Transform>> skinningTransforms(std::span<const geom::Transform> bind, std::span<const geom::Transform> current) {
    if (bind.size() != current.size())
        return Result<std::vector<geom::Transform>>::failure("skinning: " + std::to_string(bind.size()) + " bind transforms but " +
                                                             std::to_string(current.size()) + " current ones");
    std::vector<geom::Transform> out;
    out.reserve(bind.size());
    for (std::size_t j = 0; j < bind.size(); ++j) out.push_back(current[j] * bind[j].inverse());
    return out;
}

Result<geom::TriangleMesh> skinMesh(const geom::TriangleMesh& bindMesh, const SkinBinding& binding, std::span<const geom::Transform> skinning,
                                    const SkinOptions& options) {
    using R = Result<geom::TriangleMesh>;
    if (auto ok = checkBinding(binding, bindMesh.vertexCount()); !ok) return R::failureFrom(ok);
    if (skinning.size() != binding.boneCount)
        return R::failure("skinning: " + std::to_string(skinning.size()) + " bone transforms for a binding of " + std::to_string(binding.boneCount) + " bones");
    const bool dqs = options.method == SkinningMethod::DualQuaternion;
    std::vector<Affine> affine(skinning.size());
    std::vector<DualQuat> dual(dqs ? skinning.size() : 0);
    for (std::size_t j = 0; j < skinning.size(); ++j) {
        if (!skinning[j].isAffine()) return R::failure("skinning: bone " + std::to_string(j) + "'s transform is not affine");
        affine[j] = affineOf(skinning[j]);
        if (dqs) {
            if (!isRotation(skinning[j].linear(), 1e-6))
                return R::failure("dual-quaternion skinning: bone " + std::to_string(j) +
                                  "'s motion scales, shears or mirrors (only rotations and translations blend as dual quaternions); use linear blend skinning");
            dual[j] = dualOf(skinning[j]);
        }
    }
    geom::TriangleMesh out = bindMesh;
    out.cornerNormals.clear();
    const bool normals = bindMesh.hasNormals();
    const auto body = [&](std::int64_t begin, std::int64_t end) {
        for (auto v = static_cast<std::size_t>(begin); v < static_cast<std::size_t>(end); ++v) {
            const auto& p = bindMesh.positions[v];
            const auto& bones = binding.bones[v];
            const auto& weights = binding.weights[v];
            std::array<double, 3> q{}, nn{};
            if (dqs) {
                DualQuat b{{0, 0, 0, 0}, {0, 0, 0, 0}};
                const Quat& pivot = dual[bones[0]].real;
                for (int i = 0; i < kMaxInfluences; ++i) {
                    const auto s = static_cast<std::size_t>(i);
                    if (weights[s] == 0) continue;
                    const DualQuat& d = dual[bones[s]];
                    const double sign = (pivot[0] * d.real[0] + pivot[1] * d.real[1] + pivot[2] * d.real[2] + pivot[3] * d.real[3]) < 0 ? -1.0 : 1.0;
                    for (int c = 0; c < 4; ++c) {
                        b.real[static_cast<std::size_t>(c)] += sign * weights[s] * d.real[static_cast<std::size_t>(c)];
                        b.dual[static_cast<std::size_t>(c)] += sign * weights[s] * d.dual[static_cast<std::size_t>(c)];
                    }
                }
                const double norm = std::sqrt(b.real[0] * b.real[0] + b.real[1] * b.real[1] + b.real[2] * b.real[2] + b.real[3] * b.real[3]);
                for (int c = 0; c < 4; ++c) b.real[static_cast<std::size_t>(c)] /= norm, b.dual[static_cast<std::size_t>(c)] /= norm;
                const auto [w, x, y, z] = b.real;
                const auto [dw, dx, dy, dz] = b.dual;
                // The translation 2 d r* (its vector part) and the rotation of r.
                const std::array<double, 3> t{2 * (-dw * x + dx * w - dy * z + dz * y), 2 * (-dw * y + dx * z + dy * w - dz * x),
                                              2 * (-dw * z - dx * y + dy * x + dz * w)};
                const auto rotate = [&](double px, double py, double pz) {
                    const double cx = y * pz - z * py + w * px, cy = z * px - x * pz + w * py, cz = x * py - y * px + w * pz;
                    return std::array<double, 3>{px + 2 * (y * cz - z * cy), py + 2 * (z * cx - x * cz), pz + 2 * (x * cy - y * cx)};
                };
                q = rotate(p[0], p[1], p[2]);
                for (int c = 0; c < 3; ++c) q[static_cast<std::size_t>(c)] += t[static_cast<std::size_t>(c)];
                if (normals) nn = rotate(bindMesh.normals[v][0], bindMesh.normals[v][1], bindMesh.normals[v][2]);
            } else {
                std::array<double, 12> m{};
                for (int i = 0; i < kMaxInfluences; ++i) {
                    const auto s = static_cast<std::size_t>(i);
                    if (weights[s] == 0) continue;
                    for (std::size_t e = 0; e < 12; ++e) m[e] += weights[s] * affine[bones[s]].m[e];
                }
                for (std::size_t r = 0; r < 3; ++r) q[r] = m[r * 4] * p[0] + m[r * 4 + 1] * p[1] + m[r * 4 + 2] * p[2] + m[r * 4 + 3];
                if (normals) {
                    // Normals by the blended linear part's cofactor matrix (the inverse transpose up to scale).
                    const auto& n = bindMesh.normals[v];
                    const auto at = [&m](std::size_t r, std::size_t c) { return m[r * 4 + c]; };
                    for (std::size_t r = 0; r < 3; ++r) {
                        const std::size_t r1 = (r + 1) % 3, r2 = (r + 2) % 3;
                        double sum = 0;
                        for (std::size_t c = 0; c < 3; ++c) {
                            const std::size_t c1 = (c + 1) % 3, c2 = (c + 2) % 3;
                            sum += (at(r1, c1) * at(r2, c2) - at(r1, c2) * at(r2, c1)) * n[c];
                        }
                        nn[r] = sum;
                    }
                }
            }
            out.positions[v] = {static_cast<float>(q[0]), static_cast<float>(q[1]), static_cast<float>(q[2])};
            if (normals) {
                const double len = std::sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
                if (len > 0) out.normals[v] = {static_cast<float>(nn[0] / len), static_cast<float>(nn[1] / len), static_cast<float>(nn[2] / len)};
            }
        }
        return true;
    };
    geom::ParallelOptions parallel;
    parallel.threads = options.threads;
    parallel.grain = 4096;
    geom::parallelFor(static_cast<std::int64_t>(bindMesh.vertexCount()), body, parallel);
    return out;
}

}  // namespace isolab::animation
