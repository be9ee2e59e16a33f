#pragma once
/// @file Hierarchical.h
/// @brief Hierarchical radiosity (Hanrahan, Salzman and Aupperle 1991): each patch of the model
/// (an input triangle) is the root of a hierarchy of triangles (4-way splits at the edge
/// midpoints); interactions are links between nodes at whatever level the BF criterion allows
/// (refine a link while B_j F_ij A_i exceeds the threshold and the larger end can still be split),
/// so the number of links grows close to linearly with the number of leaf elements, not
/// quadratically. Form factors of links: the unoccluded point-to-disc estimate times the
/// visibility fraction from a few rays through the ray tracer's BVH. Solved by gathering along the
/// links and pushing/pulling through the hierarchy, the refinement repeated as radiosities change.

#include "RadiosityModel.h"
#include "Solver.h"
#include "Visibility.h"

namespace isolab::radiosity {

/// Solves the model by hierarchical radiosity with options.bfEpsilon, minArea, visibilitySamples,
/// tolerance, maxIterations, threads, memoryBudgetBytes and progress. The result's radiosity is
/// per model element (the hierarchy sampled at each element's centre); leaves and links say how
/// fine the hierarchy went.
Result<Solution> solveHierarchical(const Model& model, const Visibility& visibility, const SolveOptions& options);

}  // namespace isolab::radiosity
