#pragma once
/// @file Bake.h
/// @brief From element radiosity to what is shown: vertex radiosity (Gouraud: each element corner
/// the area-weighted mean of the elements round the vertex whose normals lie within 30 degrees of
/// its own, so creases such as the Cornell box's corners stay sharp), tone mapping (exposure and
/// clamping; the sRGB encoding is left to the writer and the views, which take linear RGB), and
/// the baked meshes: one per surface with the tone-mapped radiosity as vertex colours.

#include <vector>

#include "RadiosityModel.h"
#include "Solver.h"
#include "isolab/geom/TriangleMesh.h"

namespace isolab::radiosity {

/// Per element corner (3 per element, in Element::v order) the interpolated displayed radiosity.
std::vector<std::array<Rgb, 3>> cornerRadiosity(const Model& model, const Solution& solution);

/// Linear scaling of radiosity to display values in [0, 1]: value = B * scale, clamped.
struct ToneMap {
    double scale = 1;
    double exposure = 0;  ///< EV the scale includes (2^exposure)
    double white = 1;     ///< the radiosity mapped to 1 at exposure 0
    Rgb apply(const Rgb& b) const {
        const auto c = [&](double v) { return std::clamp(v * scale, 0.0, 1.0); };
        return {c(b.r), c(b.g), c(b.b)};
    }
};
/// White at the 99th percentile (by area) of the luminance of the elements that do not emit (all
/// elements when every one emits), times 2^exposure.
ToneMap autoToneMap(const Model& model, const Solution& solution, double exposure);

/// One mesh per surface: the elements with vertices split where the corner values differ (at
/// creases), colours the tone-mapped corner radiosity, normals the elements' (per vertex, the
/// mean of its group's).
struct BakedSurface {
    std::size_t surface = 0;  ///< index into Model::surfaces
    geom::TriangleMesh mesh;
    Rgb meanRadiosity;        ///< area-weighted mean B over the surface (not tone-mapped)
    double area = 0;
};
std::vector<BakedSurface> bake(const Model& model, const Solution& solution, const ToneMap& tone);

/// Every baked surface in one mesh (its vertices and triangles appended in order).
geom::TriangleMesh mergeBaked(const std::vector<BakedSurface>& baked);

/// Energy bookkeeping of a solution (luminance-weighted powers): what comes in, sum A_i (E_i + H_i)
/// with the point sources' direct irradiance H_i = (E'_i - E_i) / rho_i, and what is absorbed,
/// sum A_i (1 - rho_i) G_i with the total irradiance G_i = (B_i - E_i) / rho_i, per channel. A
/// black channel (rho = 0) reflects nothing, so its irradiance cannot be read from B: it is taken
/// from @p blackIrradiance (per element; empty: 0), which the caller gathers.
struct EnergyBalance {
    double emitted = 0;
    double absorbed = 0;
};
EnergyBalance energyBalance(const Model& model, const std::vector<Rgb>& source, const Solution& solution,
                            const std::vector<Rgb>& blackIrradiance = {});

}  // namespace isolab::radiosity
