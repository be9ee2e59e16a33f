#pragma once
/// @file SpecTransform.h
/// @brief The one way a spec file writes a placement (the CSG spec's nodes, the ray tracer's JSON
/// scene objects; docs/csg-spec.md, docs/raytracer-scene.md "Transforms"). A TRANSFORM is
///
///     {"scale": s | [sx, sy, sz], "rotate": ROTATION, "translate": [x, y, z]}
///         each key optional; applied scale first, then rotate, then translate
///     {"matrix": [16 numbers]}
///         alone: a row-major 4x4 affine matrix (last row 0, 0, 0, 1), invertible, parent-from-object,
///         the layout of a scene node's "transform" property
///     [TRANSFORM, ...]
///         applied in order, the first acting first (as POV-Ray's transform statements)
///
/// and a ROTATION is {"axis": [x, y, z], "angle_deg": a} (right-handed about the axis) or
/// [rx, ry, rz] (degrees about x, then y, then z, fixed axes). Also read, for files written before
/// the dialect was one: a ROTATION that is an array of axis-angle rotations (applied in order), and
/// "matrix" as 12 numbers (the first three rows). Every malformed transform is a SpecError at the
/// JSON pointer of the bad value. Qt-free.

#include <string>

#include <nlohmann/json.hpp>

#include "isolab/geom/Result.h"
#include "isolab/geom/Transform.h"

namespace isolab::spec {

/// The placement (parent-from-object) @p json describes; throws SpecError at its JSON pointer.
geom::Transform readTransform(const nlohmann::json& json, const std::string& path);

/// readTransform as a Result: the failure's location is the JSON pointer (for callers that do not
/// read the rest of their file with SpecReader.h).
Result<geom::Transform> parseTransform(const nlohmann::json& json, const std::string& path);

}  // namespace isolab::spec
