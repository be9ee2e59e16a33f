#pragma once
/// @file BlobsAlgorithm.h
/// @brief implicit.blobs: implicit surfaces from point sources (course notes 8.3.1): blobby
/// objects (Blinn), metaballs (Nishimura) and soft objects (Wyvill), blended by summation, CSG
/// union or a smooth union, optionally united (or smoothly blended) with the isosurface of a
/// volume: the open CT in the app, a file or a scene's volume node on the command line. One
/// parameter table drives the verb (`isolab-cli blobs`), the panel and the re-edit of the node.

#include <memory>

#include "isolab/geom/ImplicitField.h"
#include "isolab/geom/Result.h"
#include "isolab/plugin/Algorithm.h"

namespace isolab::implicit {

/// The combination tree the parameters describe (without the volume), and its level.
Result<geom::ImplicitField> blobsField(const plugin::ParameterValues& values);

std::unique_ptr<plugin::Algorithm> makeBlobsAlgorithm();

}  // namespace isolab::implicit
