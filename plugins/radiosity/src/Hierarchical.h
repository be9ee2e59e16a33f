#pragma once
/// @file Hierarchical.h
/// @brief Hierarchical radiosity (Hanrahan, Salzman and Aupperle 1991): each patch of the model
/// (an input triangle) is the root of a hierarchy of triangles (4-way splits at the edge
/// midpoints); interactions are links between nodes at whatever level the BF criterion allows
/// (HSA's BF rule: refine a link while the radiosity it brings, B_q F_pq, exceeds bfEpsilon times
/// the model's mean source radiosity and the larger end can still be split), so the leaves follow
/// minArea where light arrives strongly and the number of links grows about linearly with them. Form factors of links: the unoccluded point-to-disc estimate between the nodes' centres
/// (analytic point-to-triangle for near nodes) times the visible fraction of visibilitySamples
/// rays through the ray tracer's BVH. Solved by Jacobi sweeps, each a gather along the links and a
/// push-pull through the hierarchy, the links refined again with the new radiosities after each
/// sweep while any splits (at most 8 rounds). Partly visible links are refined harder than HSA's
/// plain rule (see Hierarchical.cpp): shadow boundaries split their receivers, objects standing on
/// a surface mark it, so no light leaks under them.
///
/// The residual (Solver.h's, over the links' system): after a sweep,
/// sum_leaves A |E' + rho H - B| (the largest channel) of the radiosity gathered from, over the
/// source power sum_i A_i E'_i of the model's elements; that is the power-weighted change the
/// sweep made. Converged when it is at most the tolerance and no link changed since the gather.

#include "RadiosityModel.h"
#include "Solver.h"
#include "Visibility.h"

namespace isolab::radiosity {

/// Solves the model by hierarchical radiosity with options.bfEpsilon, minArea (0: the mean
/// element's area / 4), visibilitySamples, tolerance, maxIterations (sweeps; 0: 200), threads,
/// memoryBudgetBytes and progress. The result's radiosity is per model element: E' + rho H at its
/// centre, H gathered through the links of the nodes of its patch hierarchy that hold the centre,
/// each source seen from the centre itself (smooth across the leaves' edges). leafTriangles, leafSurfaces and leafRadiosity
/// are the leaves themselves; links counts the links at the end, formFactors every link estimated
/// on the way. Point sources enter as E' = E + rho H_direct per node (directIrradiance).
/// @return fails for a model without light, a bad bfEpsilon or minArea, a hierarchy whose
/// estimated bytes (nodes and links as they grow, with the estimate in the message) pass
/// memoryBudgetBytes, or when progress returns false (plugin::cancelledDiagnostic).
Result<Solution> solveHierarchical(const Model& model, const Visibility& visibility, const SolveOptions& options);

}  // namespace isolab::radiosity
