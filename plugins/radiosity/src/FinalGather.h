#pragma once
/// @file FinalGather.h
/// @brief Rendering a radiosity solution by ray tracing with a final gather (Reichert 1992;
/// Lischinski, Tampieri and Greenberg 1993): through each pixel, the first element the camera
/// ray hits (the ray tracer's BVH) is shaded with
///   L = E + rho (H_sources + H_emitters + H_indirect),
/// H_sources the exact direct irradiance of the point sources (with shadows), H_emitters the
/// emitting elements' direct light by ray-cast form factors (Wallace et al., shadows by visibility
/// rays), and H_indirect the radiosity solution as the indirect term: the mean over cosine-weighted
/// hemisphere rays of the reflected radiosity B - E (Gouraud-interpolated at the hit) of what they
/// reach. The solution's blockiness and light leaks at element boundaries thus never show
/// directly. Colours are tone-mapped (Bake.h ToneMap) and sRGB-encoded.

#include <cstdint>
#include <functional>
#include <vector>

#include "Bake.h"
#include "RadiosityModel.h"
#include "Solver.h"
#include "Visibility.h"
#include "isolab/plugin/SceneRenderer.h"

namespace isolab::radiosity {

struct GatherOptions {
    int width = 640, height = 480;
    int gatherRays = 64;        ///< hemisphere rays per pixel (stratified; rounded to a square)
    int samplesPerAxis = 1;     ///< N x N jittered primary rays per pixel
    int threads = 0;
    Rgb background;             ///< linear RGB where nothing is hit
    ToneMap tone;
    /// Called from the calling thread with the finished fraction; false cancels.
    std::function<bool(double)> progress;
    /// Called once per finished tile, never two at once.
    std::function<void(const plugin::RenderTile&)> onTile;
};

struct GatherImage {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;  ///< sRGB, alpha 255 where an element was hit
    std::uint64_t rays = 0;
    bool cancelled = false;
};

/// Renders; fails for a degenerate view.
Result<GatherImage> renderFinalGather(const Model& model, const Visibility& visibility, const Solution& solution,
                                      const plugin::RenderView& view, const GatherOptions& options);

}  // namespace isolab::radiosity
