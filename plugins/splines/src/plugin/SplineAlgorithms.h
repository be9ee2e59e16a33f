#pragma once
/// @file SplineAlgorithms.h
/// @brief The splines plugin's algorithms (README.md has the table of ids and verbs): each a
/// parameter table and a run function, Qt-free, reachable from the panels and from isolab-cli.

#include <memory>

#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/IO.h"

namespace isolab::splines {

std::unique_ptr<plugin::Algorithm> makeCurveAlgorithm();       ///< splines.curve (verb curve)
std::unique_ptr<plugin::Algorithm> makeSurfaceAlgorithm();     ///< splines.surface (verb surface)
std::unique_ptr<plugin::Algorithm> makeTessellateAlgorithm();  ///< splines.tessellate (verb tessellate)
std::unique_ptr<plugin::Algorithm> makeConvertAlgorithm();     ///< splines.convert (verb convert-splines)
std::unique_ptr<plugin::Algorithm> makeEvaluateAlgorithm();    ///< splines.evaluate (verb evaluate)
std::unique_ptr<plugin::Algorithm> makeInsertKnotAlgorithm();  ///< splines.insert-knot (verb insert-knot)
std::unique_ptr<plugin::Algorithm> makeElevateAlgorithm();     ///< splines.elevate-degree (verb elevate-degree)
std::unique_ptr<plugin::Algorithm> makeRefineAlgorithm();      ///< splines.refine (verb refine-knots)

/// STEP/IGES files as scene nodes: every curve a "curve" node, every surface a "surface" node with
/// its tessellation (0.01 mm) as mesh payload, under one group named after the file.
plugin::SceneImporter makeExchangeImporter();
/// The curve and surface nodes of a subtree (in world coordinates) to a STEP or IGES file.
plugin::SceneExporter makeExchangeExporter();

}  // namespace isolab::splines
