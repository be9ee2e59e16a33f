#pragma once
/// @file CornellBox.h
/// @brief The Cornell box with its published geometry (Cornell University Program of Computer
/// Graphics, "Cornell Box Data", mm: floor, ceiling, back, red left and green right walls, the
/// short and the tall block, the light) and RGB reflectances from its measured spectra (as in
/// PBRT-v3's cornell-box scene: white 0.725 0.71 0.68, red 0.63 0.065 0.05, green 0.14 0.45
/// 0.091), the light's emission (17, 12, 4) scaled to 1 at its largest, so the material's
/// emission stays a colour in [0, 1]. The light lies 0.5 mm below the ceiling (the data puts it
/// in the ceiling's plane, where the two would overlap). Every polygon faces the box's inside
/// (the blocks face outwards). For tests, benchmarks and the data-synth scene.

#include <vector>

#include "RadiosityModel.h"
#include "isolab/plugin/Scene.h"

namespace isolab::radiosity {

struct CornellBoxOptions {
    /// Close the open front with a black (rho = 0) wall, so all light is absorbed inside (energy
    /// balance: emitted = absorbed).
    bool closedFront = false;
    bool blocks = true;
};

/// The surfaces, one per named part: "floor", "ceiling", "back wall", "left wall (red)",
/// "right wall (green)", "short block", "tall block", "light" (and "front (black)").
std::vector<Surface> cornellBox(const CornellBoxOptions& options = {});

/// The published camera: at (278, 273, -800) looking along +z, up +y, a 0.025 x 0.025 film at
/// focal length 0.035 (vertical field of view 2 atan(0.0125 / 0.035) = 39.31 degrees).
struct CornellCamera {
    Point3 position{278, 273, -800};
    Point3 target{278, 273, 0};
    Vector3 up{0, 1, 0};
    double verticalFovDegrees = 39.3076;
};

/// The box as a document scene: a group "Cornell box" holding a material node per reflectance
/// (white, red, green, light with its emission, black), one mesh node per surface referring to
/// its material, and the published camera. What data-synth/scenes/cornell-box.scene.json holds.
plugin::Scene cornellBoxScene(const CornellBoxOptions& options = {});

}  // namespace isolab::radiosity
