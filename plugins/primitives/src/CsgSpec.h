#pragma once
/// @file CsgSpec.h
/// @brief The CSG spec (docs/csg-spec.md): a JSON tree of operations (union, intersection,
/// difference) over primitives, mesh files and sweeps, each placed by a transform, read strictly
/// into a geom::CsgNode tree (CsgTree.h). Qt-free.

#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "isolab/geom/CsgTree.h"
#include "isolab/geom/Result.h"
#include "isolab/plugin/Algorithm.h"

namespace isolab::primitives {

/// A CSG spec read and checked: the tree, and the resolution it asks for.
struct CsgSpec {
    geom::CsgNodePtr root;
    double voxelMm = 0.5;             ///< "voxel_mm" (the --voxel option overrides it)
    double chordErrorFraction = 0.1;  ///< "chord_error_fraction"
    std::size_t leaves = 0;
};

/// Reads @p json (the content of @p file) into a tree. Mesh leaves are read through the context's
/// registry, relative to the spec's folder; sweep leaves are built with the sweep spec
/// (docs/sweep-spec.md). Every problem is one diagnostic "file: /json/pointer: message".
Result<CsgSpec> readCsgSpec(const nlohmann::json& json, const std::filesystem::path& file, plugin::Context& context);

}  // namespace isolab::primitives
