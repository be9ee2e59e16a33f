#pragma once
/// @file SplineSource.h
/// @brief Where the evaluate and editing algorithms get their spline: one shape of a STEP or IGES
/// file (--input, --index) or a curve or surface node of the document (--node, with --scene on
/// the command line). Qt-free.

#include <string>
#include <vector>

#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/Parameter.h"
#include "isolab/splines/Exchange.h"

namespace isolab::splines {

struct SplineSource {
    std::vector<SplineShape> shapes;  ///< the file's shapes, or the node's one
    std::size_t index = 0;            ///< the chosen one
    plugin::NodeId node = plugin::kNoNode;  ///< the node it came from (kNoNode: a file)
    const SplineShape& shape() const { return shapes[index]; }
};

/// The parameters of a source: input (positional), node, index.
std::vector<plugin::ParameterSpec> sourceParameters();

/// The spline the values name: exactly one of input and node. A node is read in its own
/// coordinates (@p world false: what an edit replaces) or placed in the scene (@p world true).
/// Failures name the option (parameter errors) or the file.
Result<SplineSource> splineSource(const plugin::ParameterValues& values, plugin::Context& context, const std::string& algorithmId, bool world);

}  // namespace isolab::splines
