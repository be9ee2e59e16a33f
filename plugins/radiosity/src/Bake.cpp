// Vertex radiosity, tone mapping, baked meshes and the energy balance (Bake.h).
#include "Bake.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace isolab::radiosity {

namespace {

constexpr double kCreaseCos = 0.86602540378443865;  // cos 30 degrees

/// For each point, the elements that use it.
std::vector<std::vector<std::uint32_t>> elementsAround(const Model& model) {
    std::vector<std::vector<std::uint32_t>> around(model.points.size());
    for (std::uint32_t e = 0; e < model.size(); ++e)
        for (std::uint32_t v : model.elements[e].v) around[v].push_back(e);
    return around;
}

/// The elements round @p vertex on the same surface whose normals are within 30 degrees of
/// element @p e's (e among them).
template <class Visit>
void smoothNeighbours(const Model& model, const std::vector<std::uint32_t>& around, std::uint32_t e, Visit&& visit) {
    const Element& self = model.elements[e];
    for (std::uint32_t f : around) {
        const Element& other = model.elements[f];
        if (other.surface == self.surface && dot(other.normal, self.normal) >= kCreaseCos) visit(f);
    }
}

}  // namespace

std::vector<std::array<Rgb, 3>> cornerRadiosity(const Model& model, const Solution& solution) {
    const auto around = elementsAround(model);
    std::vector<std::array<Rgb, 3>> out(model.size());
    for (std::uint32_t e = 0; e < model.size(); ++e)
        for (std::size_t k = 0; k < 3; ++k) {
            Rgb sum;
            double area = 0;
            smoothNeighbours(model, around[model.elements[e].v[k]], e, [&](std::uint32_t f) {
                sum += solution.displayed(f, model) * model.elements[f].area;
                area += model.elements[f].area;
            });
            out[e][k] = area > 0 ? sum / area : solution.displayed(e, model);
        }
    return out;
}

ToneMap autoToneMap(const Model& model, const Solution& solution, double exposure) {
    std::vector<std::pair<double, double>> lumArea;  // (luminance, area)
    double total = 0;
    for (int pass = 0; pass < 2 && lumArea.empty(); ++pass)
        for (std::size_t e = 0; e < model.size(); ++e) {
            if (pass == 0 && model.emission(e).maxComponent() > 0) continue;
            lumArea.emplace_back(luminance(solution.displayed(e, model)), model.elements[e].area);
            total += model.elements[e].area;
        }
    std::sort(lumArea.begin(), lumArea.end());
    double white = 0, acc = 0;
    for (const auto& [lum, area] : lumArea) {
        acc += area;
        white = lum;
        if (acc >= 0.99 * total) break;
    }
    ToneMap t;
    t.exposure = exposure;
    t.white = white > 0 ? white : 1;
    t.scale = std::exp2(exposure) / t.white;
    return t;
}

std::vector<BakedSurface> bake(const Model& model, const Solution& solution, const ToneMap& tone) {
    const auto corners = cornerRadiosity(model, solution);
    const auto around = elementsAround(model);
    std::vector<BakedSurface> out(model.surfaces.size());
    for (std::size_t s = 0; s < out.size(); ++s) out[s].surface = s;
    // Vertices of a baked mesh: (point, the smallest element index of its smooth group).
    std::vector<std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t>> made(model.surfaces.size());
    std::vector<std::vector<Vector3>> normalSums(model.surfaces.size());
    for (std::uint32_t e = 0; e < model.size(); ++e) {
        const Element& el = model.elements[e];
        BakedSurface& b = out[el.surface];
        b.meanRadiosity += solution.displayed(e, model) * el.area;
        b.area += el.area;
        std::array<std::uint32_t, 3> tri{};
        for (std::size_t k = 0; k < 3; ++k) {
            std::uint32_t group = e;
            Vector3 normal{0, 0, 0};
            smoothNeighbours(model, around[el.v[k]], e, [&](std::uint32_t f) {
                group = std::min(group, f);
                normal = normal + model.elements[f].normal * model.elements[f].area;
            });
            auto [it, fresh] = made[el.surface].try_emplace({el.v[k], group}, static_cast<std::uint32_t>(b.mesh.positions.size()));
            if (fresh) {
                const Point3& p = model.points[el.v[k]];
                b.mesh.positions.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
                const Rgb c = tone.apply(corners[e][k]);
                b.mesh.colours.push_back({static_cast<float>(c.r), static_cast<float>(c.g), static_cast<float>(c.b)});
                normalSums[el.surface].push_back(normal);
            }
            tri[k] = it->second;
        }
        b.mesh.triangles.push_back(tri);
    }
    for (std::size_t s = 0; s < out.size(); ++s) {
        BakedSurface& b = out[s];
        if (b.area > 0) b.meanRadiosity = b.meanRadiosity / b.area;
        for (const Vector3& n : normalSums[s]) {
            const Vector3 u = length(n) > 0 ? normalized(n) : Vector3{0, 0, 1};
            b.mesh.normals.push_back({static_cast<float>(u.x), static_cast<float>(u.y), static_cast<float>(u.z)});
        }
    }
    return out;
}

geom::TriangleMesh mergeBaked(const std::vector<BakedSurface>& baked) {
    geom::TriangleMesh all;
    for (const BakedSurface& b : baked) {
        const auto base = static_cast<std::uint32_t>(all.positions.size());
        all.positions.insert(all.positions.end(), b.mesh.positions.begin(), b.mesh.positions.end());
        all.normals.insert(all.normals.end(), b.mesh.normals.begin(), b.mesh.normals.end());
        all.colours.insert(all.colours.end(), b.mesh.colours.begin(), b.mesh.colours.end());
        for (const auto& t : b.mesh.triangles) all.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    }
    return all;
}

EnergyBalance energyBalance(const Model& model, const std::vector<Rgb>& source, const Solution& solution,
                            const std::vector<Rgb>& blackIrradiance) {
    Rgb in, absorbed;
    for (std::size_t i = 0; i < model.size(); ++i) {
        const double a = model.elements[i].area;
        const Rgb& rho = model.reflectance(i);
        const Rgb& e = model.emission(i);
        const Rgb b = solution.displayed(i, model);
        for (int c = 0; c < 3; ++c) {
            in[c] += a * e[c];
            if (rho[c] > 0) {
                in[c] += a * (source[i][c] - e[c]) / rho[c];
                absorbed[c] += a * (1 - rho[c]) * (b[c] - e[c]) / rho[c];
            } else if (i < blackIrradiance.size()) {
                absorbed[c] += a * blackIrradiance[i][c];
            }
        }
    }
    return {luminance(in), luminance(absorbed)};
}

}  // namespace isolab::radiosity
