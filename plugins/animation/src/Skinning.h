#pragma once
/// @file Skinning.h
/// @brief A mesh that moves with a skeleton: automatic weights (distance or heat diffusion) and
/// the two standard deformers, linear blend skinning and dual-quaternion skinning. Qt- and VTK-free.
///
/// Frames and units: the mesh, the bones and every transform are in the same (scene) coordinates,
/// mm. A joint's skinning transform is currentWorldFromJoint × inverse(bindWorldFromJoint): the
/// motion of the bone since the bind pose (skinningTransforms()).
///
/// - Linear blend skinning (LBS; Magnenat-Thalmann et al. 1988): v' = Σ w_j S_j v. Fast; volume
///   collapses where bones twist (the "candy wrapper") or bend sharply.
/// - Dual-quaternion skinning (DQS; Kavan, Collins, Žára, O'Sullivan 2007/2008): each S_j as a unit
///   dual quaternion, blended Σ w_j q̂_j with each sign chosen on the first influence's hemisphere,
///   normalised, applied. Keeps a twisted limb's radius; needs rigid transforms (rotation and
///   translation only), so a scaled or sheared S_j is refused.
/// - Distance weights: w_j ∝ 1 / d_j^falloff over the influences nearest bone segments, d_j the
///   distance from the vertex to bone j's segment; sums to one.
/// - Heat weights (Baran & Popović 2007, "Automatic rigging and animation of 3D characters"): for
///   every bone j solve (L + M H) w_j = M H p_j on the mesh, L the cotangent Laplacian, M the
///   lumped (one third of the area) mass, H_ii = c / d_i² with d_i the distance to the nearest bone
///   and c = 1, p_j(i) = 1 where bone j is the nearest; the solution diffuses each bone's weight
///   over the surface like heat, so it follows the surface's shape rather than straight-line
///   distance. The visibility test of the paper is left out (every bone is taken as visible), so
///   weights can leak across a narrow gap between limbs. Solved by Eigen's sparse LDLT, once
///   factorised for all bones. Each vertex keeps its `maxInfluences` largest weights, renormalised.

#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "isolab/geom/Point3.h"
#include "isolab/geom/Result.h"
#include "isolab/geom/Transform.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::animation {

/// A bone as the segment from its joint to its child joint (or its end site), bind pose, mm.
struct BoneSegment {
    geom::Point3 from, to;
};

inline constexpr int kMaxInfluences = 4;

/// Per vertex, up to four bones and their weights (unused slots weight 0; weights sum to 1).
struct SkinBinding {
    std::size_t boneCount = 0;
    std::vector<std::array<std::uint32_t, kMaxInfluences>> bones;  ///< #V
    std::vector<std::array<float, kMaxInfluences>> weights;        ///< #V, non-increasing, summing to 1
};

enum class WeightMethod { Distance, Heat };
enum class SkinningMethod { LinearBlend, DualQuaternion };

struct WeightOptions {
    WeightMethod method = WeightMethod::Heat;
    int maxInfluences = kMaxInfluences;  ///< 1..4
    double falloff = 2;                  ///< distance weights: the power of 1 / d
    std::size_t maxMemoryBytes = 0;      ///< heat: the budget for the Laplacian's factor (0: no check)
};

/// Automatic weights of @p mesh for @p bones. Fails for an empty mesh or no bones, non-finite
/// positions, a bone of zero length, or (heat) a factor beyond the memory budget or a mesh whose
/// Laplacian cannot be factorised (it then names the reason; distance weights always work).
Result<SkinBinding> automaticWeights(const geom::TriangleMesh& mesh, std::span<const BoneSegment> bones, const WeightOptions& options = {});

/// Checks a binding against a mesh and a bone count (sizes, indices, finite weights summing to 1).
Status checkBinding(const SkinBinding& binding, std::size_t vertexCount);

/// S_j = current_j × inverse(bind_j) for every joint (same lengths; fails otherwise).
Result<std::vector<geom::Transform>> skinningTransforms(std::span<const geom::Transform> bindWorldFromJoint,
                                                        std::span<const geom::Transform> currentWorldFromJoint);

struct SkinOptions {
    SkinningMethod method = SkinningMethod::DualQuaternion;
    int threads = 0;  ///< geom::parallelFor's rule (0: every core)
};

/// The bind mesh deformed by the skinning transforms (one per bone of the binding): positions
/// and, where the mesh has them, normals (corner normals are dropped; colours kept). Fails for a
/// binding that does not match the mesh, a transform count other than binding.boneCount, or (DQS)
/// a transform that is not rigid.
Result<geom::TriangleMesh> skinMesh(const geom::TriangleMesh& bindMesh, const SkinBinding& binding, std::span<const geom::Transform> skinning,
                                    const SkinOptions& options = {});

}  // namespace isolab::animation
