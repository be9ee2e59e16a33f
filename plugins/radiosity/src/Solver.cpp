// The radiosity solvers (Solver.h): the source term of point sources, element-to-element form
// factors, the matrix iterations, progressive refinement and the direct solve.
#include "Solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <unordered_map>

#include <Eigen/Dense>

#include "Hierarchical.h"
#include "isolab/geom/Parallel.h"
#include "isolab/plugin/Algorithm.h"
#include "isolab/volume/MemoryBudget.h"

namespace isolab::radiosity {

namespace {

constexpr const char* kAlgorithm = "radiosity.solve";

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

/// A deterministic seed per element pair (so a solve is reproducible whatever the threads do).
std::uint64_t pairSeed(std::size_t i, std::size_t j) { return detail::deriveSeed(i, j); }

/// The power-weighted norm of per-element values: the largest channel of sum_i A_i |v_i|.
double powerNorm(const Model& model, const std::vector<Rgb>& v) {
    Rgb sum;
    for (std::size_t i = 0; i < v.size(); ++i) sum += absolute(v[i]) * model.elements[i].area;
    return sum.maxComponent();
}

/// The fraction done for progress, from the residual on a log scale (1 at the tolerance).
double fractionOf(double residual, double tolerance) {
    if (!(residual > tolerance)) return 1;
    if (!(residual < 1)) return 0;
    return std::clamp(std::log(residual) / std::log(tolerance), 0.0, 1.0);
}

/// Form factor from point @p x (normal @p n) to the source triangle @p t with @p samples rays
/// (seeded by @p seed): ray cast (Wallace), or, with @p analytic or near the source, the analytic
/// value times the visible fraction of the source's sample points.
double pointToSource(const Visibility& visibility, const Point3& x, const Vector3& n, const Triangle& t, int samples, bool analytic,
                     std::uint64_t seed) {
    const Point3 centre = t.centroid();
    const Vector3 normal = t.normal();
    // Facing away, without a ray: x behind the source's plane (it emits from its front only), or
    // all of the source behind x's tangent plane.
    if (dot(normal, x - centre) <= 0) return 0;
    if (dot(n, t.a - x) <= 0 && dot(n, t.b - x) <= 0 && dot(n, t.c - x) <= 0) return 0;
    // Wallace's disc estimate fails for a source close to the receiver (neighbours across a
    // crease: up to 8 % low): there the analytic value times the visible fraction stands in.
    const bool near = lengthSquared(centre - x) < 4 * t.area();
    const int k = std::max(1, samples);
    if (analytic || near) {
        const Point3 corners[3] = {t.a, t.b, t.c};
        const double f = pointToPolygon(x, n, corners);
        if (f <= 0) return 0;
        int seen = 0;
        const double u0 = static_cast<double>(seed >> 11) * 0x1.0p-53;
        for (int s = 0; s < k; ++s) {
            // Points along a low-discrepancy sequence folded into the triangle.
            double u = std::fmod(u0 + 0.7548776662466927 * (s + 0.5), 1.0), v = std::fmod(u0 + 0.5698402909980532 * (s + 0.5), 1.0);
            if (u + v > 1) u = 1 - u, v = 1 - v;
            if (visibility.visible(x, t.at(u, v))) ++seen;
        }
        return f * seen / k;
    }
    return pointToTriangleRayCast(x, n, t, k, &visibility, seed);
}

/// Form factor from element @p i's centre to element @p j (see SolveOptions::formFactors; the
/// hemicube is computed a row at a time, not here).
double elementFormFactor(const Model& model, const Visibility& visibility, const SolveOptions& options, std::size_t i, std::size_t j) {
    if (i == j) return 0;
    const Element& ei = model.elements[i];
    return pointToSource(visibility, ei.centre, ei.normal, model.triangle(j), options.raySamples, options.formFactors == FormFactorMethod::Analytic,
                         pairSeed(i, j));
}

/// Row i of the form factors (from element i to every element), into @p row.
void formFactorRow(const Model& model, const Visibility& visibility, const SolveOptions& options, const std::vector<Triangle>& triangles,
                   const Hemicube* hemicube, std::size_t i, std::vector<double>& row) {
    if (hemicube) {
        const Element& e = model.elements[i];
        hemicube->formFactors(e.centre, e.normal, triangles, row, static_cast<std::int64_t>(i), pairSeed(i, 0));
        return;
    }
    row.assign(model.size(), 0.0);
    for (std::size_t j = 0; j < model.size(); ++j) row[j] = elementFormFactor(model, visibility, options, i, j);
}

std::vector<Triangle> triangles(const Model& model) {
    std::vector<Triangle> out;
    out.reserve(model.size());
    for (std::size_t e = 0; e < model.size(); ++e) out.push_back(model.triangle(e));
    return out;
}

/// The hemicube needs an even resolution (its side faces are half as high): odd ones round up.
int evenResolution(int resolution) { return std::clamp(resolution + (resolution & 1), 2, 16384); }

Result<Solution> cancelled() { return Result<Solution>::failure({plugin::cancelledDiagnostic(kAlgorithm)}); }

/// What every method starts from: the source term and its power (fails without light).
struct Start {
    std::vector<Rgb> source;
    double power = 0;
};
Result<Start> start(const Model& model, const Visibility& visibility, int threads) {
    Start s;
    s.source = sourceTerm(model, visibility, threads);
    s.power = powerNorm(model, s.source);
    if (!(s.power > 0))
        return Result<Start>::failure("nothing emits light: no surface's material has an emission and no light reaches a surface "
                                      "(give a material an emission colour, or add a light)");
    if (!std::isfinite(s.power)) return Result<Start>::failure("the light sources give non-finite radiosity");
    return s;
}

/// What the matrix methods start from: the form factor matrix and a solution named for the method.
struct MatrixStart {
    FormFactorMatrix matrix;
    Solution solution;
};
Result<MatrixStart> matrixStart(const Model& model, const Visibility& visibility, const SolveOptions& options) {
    auto matrix = formFactorMatrix(model, visibility, options);
    if (!matrix) return Result<MatrixStart>::failureFrom(matrix);
    MatrixStart start{std::move(*matrix), {}};
    start.solution.method = solverMethodName(options.method);
    start.solution.formFactors = model.size() * model.size();
    return start;
}

/// Jacobi and Gauss-Seidel sweeps over the matrix.
Result<Solution> solveIterative(const Model& model, const Visibility& visibility, const SolveOptions& options, const Start& s) {
    const std::size_t n = model.size();
    auto begun = matrixStart(model, visibility, options);
    if (!begun) return Result<Solution>::failureFrom(begun);
    const FormFactorMatrix& matrix = begun->matrix;
    Solution& out = begun->solution;
    out.radiosity = s.source;
    std::vector<Rgb> next(n);
    const bool jacobi = options.method == SolverMethod::Jacobi;
    const int limit = options.maxIterations > 0 ? options.maxIterations : 1000;
    for (int sweep = 0; sweep < limit; ++sweep) {
        std::vector<Rgb>& target = jacobi ? next : out.radiosity;
        for (std::size_t i = 0; i < n; ++i) {
            Rgb gathered;
            const float* row = &matrix.f[i * n];
            for (std::size_t j = 0; j < n; ++j) gathered += out.radiosity[j] * static_cast<double>(row[j]);
            target[i] = s.source[i] + model.reflectance(i) * gathered;
        }
        if (jacobi) out.radiosity.swap(next);
        ++out.iterations;
        out.residual = residualOf(model, matrix, s.source, out.radiosity);
        out.residuals.push_back(out.residual);
        if (options.progress && !options.progress(fractionOf(out.residual, options.tolerance), out.residual)) return cancelled();
        if (out.residual <= options.tolerance) {
            out.converged = true;
            break;
        }
    }
    return std::move(begun->solution);
}

/// Southwell: relax the element with the largest residual power, one at a time.
Result<Solution> solveSouthwell(const Model& model, const Visibility& visibility, const SolveOptions& options, const Start& s) {
    const std::size_t n = model.size();
    auto begun = matrixStart(model, visibility, options);
    if (!begun) return Result<Solution>::failureFrom(begun);
    const FormFactorMatrix& matrix = begun->matrix;
    Solution& out = begun->solution;
    out.radiosity.assign(n, Rgb{});
    std::vector<Rgb> residual = s.source;  // r = E' - (I - rho F) B with B = 0
    const long long limit = options.maxIterations > 0 ? options.maxIterations : static_cast<long long>(100 * n + 1000);
    for (long long step = 0; step < limit; ++step) {
        std::size_t best = 0;
        double bestPower = -1;
        for (std::size_t i = 0; i < n; ++i) {
            const double p = absolute(residual[i]).maxComponent() * model.elements[i].area;
            if (p > bestPower) bestPower = p, best = i;
        }
        const Rgb delta = residual[best];
        out.radiosity[best] += delta;
        residual[best] = {};
        for (std::size_t j = 0; j < n; ++j)
            if (j != best) residual[j] += model.reflectance(j) * delta * static_cast<double>(matrix.at(j, best));
        ++out.iterations;
        if (out.iterations % std::max<std::size_t>(1, n / 4) == 0 || bestPower <= 0) {
            out.residual = powerNorm(model, residual) / s.power;
            out.residuals.push_back(out.residual);
            if (options.progress && !options.progress(fractionOf(out.residual, options.tolerance), out.residual)) return cancelled();
            if (out.residual <= options.tolerance) {
                out.converged = true;
                break;
            }
        }
    }
    out.residual = powerNorm(model, residual) / s.power;
    out.converged = out.residual <= options.tolerance;
    return std::move(begun->solution);
}

/// Progressive refinement's ambient term (Cohen et al. 1988): the unshot power @p unshotPower
/// (sum A B_unshot) spread evenly over the model and reflected without end, 1 / (1 - rho_mean) times.
Rgb ambientOf(const Model& model, const Rgb& unshotPower) {
    double area = 0;
    Rgb rhoArea;
    for (std::size_t i = 0; i < model.size(); ++i) {
        area += model.elements[i].area;
        rhoArea += model.reflectance(i) * model.elements[i].area;
    }
    const Rgb rhoMean = rhoArea / area;
    return Rgb{1 / (1 - rhoMean.r), 1 / (1 - rhoMean.g), 1 / (1 - rhoMean.b)} * (unshotPower / area);
}

/// Progressive refinement: shoot the unshot radiosity of the brightest element to every other.
Result<Solution> solveProgressive(const Model& model, const Visibility& visibility, const SolveOptions& options, const Start& s) {
    const std::size_t n = model.size();
    Solution out;
    out.method = solverMethodName(options.method);
    out.radiosity = s.source;
    std::vector<Rgb> unshot = s.source;
    const bool hemicubeMethod = options.formFactors == FormFactorMethod::Hemicube;
    std::optional<Hemicube> hemicube;
    std::vector<Triangle> tris;
    if (hemicubeMethod) {
        hemicube.emplace(evenResolution(options.hemicubeResolution));
        tris = triangles(model);
    }
    std::vector<double> row(n, 0.0);
    const long long limit = options.maxIterations > 0 ? options.maxIterations : static_cast<long long>(20 * n + 1000);
    const int reportEvery = static_cast<int>(std::clamp<std::size_t>(n / 64, 1, 256));
    geom::ParallelOptions parallel{.threads = options.threads, .grain = 512, .progress = {}};
    for (long long shot = 0; shot < limit; ++shot) {
        std::size_t best = 0;
        double bestPower = -1;
        for (std::size_t i = 0; i < n; ++i) {
            const double p = unshot[i].maxComponent() * model.elements[i].area;
            if (p > bestPower) bestPower = p, best = i;
        }
        if (!(bestPower > 0)) break;
        const Rgb delta = unshot[best];
        unshot[best] = {};
        const double shooterArea = model.elements[best].area;
        if (hemicubeMethod) {
            // F_{best j} by the hemicube at the shooter, then F_{j best} = F_{best j} A_best / A_j.
            const Element& e = model.elements[best];
            hemicube->formFactors(e.centre, e.normal, tris, row, static_cast<std::int64_t>(best), pairSeed(best, static_cast<std::size_t>(shot)));
            for (std::size_t j = 0; j < n; ++j)
                if (row[j] > 0) row[j] *= shooterArea / model.elements[j].area;
        } else {
            geom::parallelFor(static_cast<std::int64_t>(n), [&](std::int64_t b, std::int64_t e) {
                for (std::int64_t j = b; j < e; ++j)
                    row[static_cast<std::size_t>(j)] = elementFormFactor(model, visibility, options, static_cast<std::size_t>(j), best);
                return true;
            }, parallel);
        }
        for (std::size_t j = 0; j < n; ++j) {
            if (row[j] <= 0) continue;
            const Rgb received = model.reflectance(j) * delta * row[j];
            out.radiosity[j] += received;
            unshot[j] += received;
        }
        out.formFactors += n;
        ++out.iterations;
        if (out.iterations % reportEvery == 0) {
            out.residual = powerNorm(model, unshot) / s.power;
            out.residuals.push_back(out.residual);
            if (options.progress && !options.progress(fractionOf(out.residual, options.tolerance), out.residual)) return cancelled();
            if (out.residual <= options.tolerance) break;
        }
    }
    out.residual = powerNorm(model, unshot) / s.power;
    out.converged = out.residual <= options.tolerance;
    if (options.ambient) {
        Rgb unshotPower;
        for (std::size_t i = 0; i < n; ++i) unshotPower += unshot[i] * model.elements[i].area;
        out.ambient = ambientOf(model, unshotPower);
    }
    return out;
}

/// Progressive refinement with substructuring (Cohen, Greenberg, Immel and Brock 1986; Cohen et al.
/// 1988): the patches (the surfaces' input triangles) shoot, the elements receive. A patch's unshot
/// radiosity is the area average of what its elements received; its shot reaches every element j
/// through F(j <- patch), from j's centre to the patch triangle with 4 raySamples rays (analytic
/// times the visible fraction near it). So the shots number a few times the patches, not the
/// elements; the cost is the patches' uniform shooting (the detail inside a patch is received,
/// not re-emitted, within its own shot).
Result<Solution> solveProgressivePatches(const Model& model, const Visibility& visibility, const SolveOptions& options, const Start& s) {
    const std::size_t n = model.size();
    // The patches that hold elements, and each element's patch.
    std::vector<std::uint32_t> patchOf(n);
    std::unordered_map<std::uint64_t, std::uint32_t> index;
    struct Patch {
        Triangle tri;
        double area = 0;  ///< of its elements
        Rgb unshot;       ///< radiosity (the area average over its elements)
    };
    std::vector<Patch> patches;
    for (std::size_t e = 0; e < n; ++e) {
        const Element& el = model.elements[e];
        const std::uint64_t key = (static_cast<std::uint64_t>(el.surface) << 32) | el.patch;
        auto [it, added] = index.try_emplace(key, static_cast<std::uint32_t>(patches.size()));
        if (added) patches.push_back({model.patchTriangle(e), 0, {}});
        patchOf[e] = it->second;
        patches[it->second].area += el.area;
        patches[it->second].unshot += s.source[e] * el.area;
    }
    for (Patch& p : patches) p.unshot = p.unshot / p.area;
    const auto unshotPower = [&] {
        Rgb sum;
        for (const Patch& p : patches) sum += absolute(p.unshot) * p.area;
        return sum.maxComponent();
    };

    Solution out;
    out.method = solverMethodName(options.method);
    out.radiosity = s.source;
    const int samples = 4 * std::max(1, options.raySamples);
    std::vector<double> row(n, 0.0);
    std::vector<Rgb> gathered(patches.size());
    const long long limit = options.maxIterations > 0 ? options.maxIterations : static_cast<long long>(50 * patches.size() + 1000);
    geom::ParallelOptions parallel{.threads = options.threads, .grain = 512, .progress = {}};
    for (long long shot = 0; shot < limit; ++shot) {
        std::size_t best = 0;
        double bestPower = -1;
        for (std::size_t p = 0; p < patches.size(); ++p) {
            const double power = patches[p].unshot.maxComponent() * patches[p].area;
            if (power > bestPower) bestPower = power, best = p;
        }
        if (!(bestPower > 0)) break;
        const Rgb delta = patches[best].unshot;
        patches[best].unshot = {};
        const Triangle& source = patches[best].tri;
        const std::uint64_t seed = pairSeed(best, static_cast<std::size_t>(shot));
        if (!geom::parallelFor(static_cast<std::int64_t>(n), [&](std::int64_t b, std::int64_t e) {
                for (auto j = static_cast<std::size_t>(b); j < static_cast<std::size_t>(e); ++j) {
                    const Element& el = model.elements[j];
                    row[j] = patchOf[j] == best ? 0.0
                                                : pointToSource(visibility, el.centre, el.normal, source, samples,
                                                                options.formFactors == FormFactorMethod::Analytic, detail::deriveSeed(seed, j));
                }
                return true;
            }, parallel))
            return cancelled();
        std::fill(gathered.begin(), gathered.end(), Rgb{});
        for (std::size_t j = 0; j < n; ++j) {
            if (row[j] <= 0) continue;
            const Rgb received = model.reflectance(j) * delta * row[j];
            out.radiosity[j] += received;
            gathered[patchOf[j]] += received * model.elements[j].area;
        }
        for (std::size_t p = 0; p < patches.size(); ++p) patches[p].unshot += gathered[p] / patches[p].area;
        out.formFactors += n;
        ++out.iterations;
        out.residual = unshotPower() / s.power;
        out.residuals.push_back(out.residual);
        if (options.progress && !options.progress(fractionOf(out.residual, options.tolerance), out.residual)) return cancelled();
        if (out.residual <= options.tolerance) break;
    }
    out.residual = unshotPower() / s.power;
    out.converged = out.residual <= options.tolerance;
    if (options.ambient) {
        Rgb left;
        for (const Patch& p : patches) left += p.unshot * p.area;
        out.ambient = ambientOf(model, left);
    }
    return out;
}

Result<Solution> solveDirect(const Model& model, const Visibility& visibility, const SolveOptions& options, const Start& s) {
    const std::size_t n = model.size();
    if (options.memoryBudgetBytes > 0 && n * n * 8 + formFactorMatrixBytes(n) > options.memoryBudgetBytes)
        return Result<Solution>::failure("the direct solve of " + std::to_string(n) + " elements needs about " +
                                         volume::formatBytes(static_cast<std::uint64_t>(n) * n * 12) + ", beyond the memory budget");
    auto begun = matrixStart(model, visibility, options);
    if (!begun) return Result<Solution>::failureFrom(begun);
    const FormFactorMatrix& matrix = begun->matrix;
    Solution& out = begun->solution;
    out.radiosity.assign(n, Rgb{});
    for (int c = 0; c < 3; ++c) {
        Eigen::MatrixXd k = Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
        Eigen::VectorXd e(static_cast<Eigen::Index>(n));
        for (std::size_t i = 0; i < n; ++i) {
            const double rho = model.reflectance(i)[c];
            for (std::size_t j = 0; j < n; ++j) k(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) -= rho * matrix.at(i, j);
            e(static_cast<Eigen::Index>(i)) = s.source[i][c];
        }
        const Eigen::VectorXd b = k.partialPivLu().solve(e);
        for (std::size_t i = 0; i < n; ++i) out.radiosity[i][c] = b(static_cast<Eigen::Index>(i));
    }
    out.iterations = 1;
    out.residual = residualOf(model, matrix, s.source, out.radiosity);
    out.residuals.push_back(out.residual);
    out.converged = true;
    return std::move(begun->solution);
}

}  // namespace

const char* solverMethodName(SolverMethod method) {
    switch (method) {
        case SolverMethod::Jacobi: return "jacobi";
        case SolverMethod::GaussSeidel: return "gauss-seidel";
        case SolverMethod::Southwell: return "southwell";
        case SolverMethod::Progressive: return "progressive";
        case SolverMethod::Hierarchical: return "hierarchical";
        case SolverMethod::Direct: return "direct";
    }
    return "?";
}

std::optional<SolverMethod> solverMethodFromName(const std::string& name) {
    for (SolverMethod m : {SolverMethod::Jacobi, SolverMethod::GaussSeidel, SolverMethod::Southwell, SolverMethod::Progressive,
                           SolverMethod::Hierarchical, SolverMethod::Direct})
        if (name == solverMethodName(m)) return m;
    return std::nullopt;
}

Rgb directIrradiance(const Model& model, const Visibility& visibility, const Point3& p, const Vector3& n) {
    Rgb h;
    const double far = 4 * std::max(visibility.sceneSize(), 1.0);
    for (const PointSource& s : model.sources) {
        if (s.kind == PointSource::Kind::Directional) {
            const Vector3 toLight = normalized(s.direction * -1.0);
            const double c = dot(n, toLight);
            if (c > 0 && visibility.visible(p, p + toLight * far)) h += s.irradiance * c;
            continue;
        }
        const Vector3 d = s.position - p;
        const double r2 = dot(d, d);
        if (!(r2 > 0)) continue;
        const Vector3 toLight = d / std::sqrt(r2);
        const double c = dot(n, toLight);
        if (c <= 0) continue;
        if (s.kind == PointSource::Kind::Spot && dot(toLight * -1.0, normalized(s.direction)) < s.cosCone) continue;
        if (!visibility.visible(p, s.position)) continue;
        h += s.irradiance * (c * 1e6 / r2);  // irradiance at 1000 mm, inverse square
    }
    return h;
}

std::vector<Rgb> sourceTerm(const Model& model, const Visibility& visibility, int threads) {
    std::vector<Rgb> out(model.size());
    geom::parallelFor(static_cast<std::int64_t>(model.size()), [&](std::int64_t b, std::int64_t e) {
        for (auto i = static_cast<std::size_t>(b); i < static_cast<std::size_t>(e); ++i) {
            out[i] = model.emission(i);
            if (!model.sources.empty())
                out[i] += model.reflectance(i) * directIrradiance(model, visibility, model.elements[i].centre, model.elements[i].normal);
        }
        return true;
    }, {.threads = threads, .grain = 1024, .progress = {}});
    return out;
}

std::size_t formFactorMatrixBytes(std::size_t elements) { return elements * elements * sizeof(float); }

Result<FormFactorMatrix> formFactorMatrix(const Model& model, const Visibility& visibility, const SolveOptions& options) {
    using R = Result<FormFactorMatrix>;
    const std::size_t n = model.size();
    const double bytes = static_cast<double>(n) * static_cast<double>(n) * sizeof(float);
    if ((options.memoryBudgetBytes > 0 && bytes > static_cast<double>(options.memoryBudgetBytes)) || bytes > 64.0 * (1ull << 30))
        return R::failure("the form factor matrix of " + std::to_string(n) + " elements needs " + volume::formatBytes(static_cast<std::uint64_t>(bytes)) +
                          ", beyond the memory budget: use the progressive or hierarchical solver, or a larger element size");
    FormFactorMatrix m;
    m.n = n;
    m.f.assign(n * n, 0.0f);
    const bool hemicubeMethod = options.formFactors == FormFactorMethod::Hemicube;
    std::optional<Hemicube> hemicube;
    std::vector<Triangle> tris;
    if (hemicubeMethod) {
        hemicube.emplace(evenResolution(options.hemicubeResolution));
        tris = triangles(model);
    }
    std::mutex progressMutex;
    const bool done = geom::parallelFor(static_cast<std::int64_t>(n), [&](std::int64_t b, std::int64_t e) {
        std::vector<double> row;
        for (auto i = static_cast<std::size_t>(b); i < static_cast<std::size_t>(e); ++i) {
            formFactorRow(model, visibility, options, tris, hemicube ? &*hemicube : nullptr, i, row);
            for (std::size_t j = 0; j < n; ++j) m.f[i * n + j] = static_cast<float>(row[j]);
        }
        return true;
    }, {.threads = options.threads, .grain = 8, .progress = [&](double fraction) {
        return !options.progress || options.progress(0.5 * fraction, 1.0);
    }});
    if (!done) return R::failure({plugin::cancelledDiagnostic(kAlgorithm)});
    return m;
}

double residualOf(const Model& model, const FormFactorMatrix& matrix, const std::vector<Rgb>& source, const std::vector<Rgb>& b) {
    const std::size_t n = model.size();
    std::vector<Rgb> r(n);
    for (std::size_t i = 0; i < n; ++i) {
        Rgb gathered;
        for (std::size_t j = 0; j < n; ++j) gathered += b[j] * static_cast<double>(matrix.at(i, j));
        r[i] = source[i] + model.reflectance(i) * gathered - b[i];
    }
    const double power = powerNorm(model, source);
    return power > 0 ? powerNorm(model, r) / power : 0;
}

Result<Solution> solve(const Model& model, const Visibility& visibility, const SolveOptions& options) {
    const auto t0 = Clock::now();
    if (model.size() == 0) return Result<Solution>::failure("the model has no elements");
    if (!(options.tolerance > 0) || !std::isfinite(options.tolerance))
        return Result<Solution>::failure("the tolerance must be a positive residual (e.g. 0.01 for 1 %)");
    auto s = start(model, visibility, options.threads);  // fails without light, for every method alike
    if (!s) return Result<Solution>::failureFrom(s);
    Result<Solution> out = Result<Solution>::failure("unknown solver");
    switch (options.method) {
        case SolverMethod::Jacobi:
        case SolverMethod::GaussSeidel: out = solveIterative(model, visibility, options, *s); break;
        case SolverMethod::Southwell: out = solveSouthwell(model, visibility, options, *s); break;
        case SolverMethod::Progressive:
            out = options.substructure ? solveProgressivePatches(model, visibility, options, *s) : solveProgressive(model, visibility, options, *s);
            break;
        case SolverMethod::Direct: out = solveDirect(model, visibility, options, *s); break;
        case SolverMethod::Hierarchical: out = solveHierarchical(model, visibility, options); break;
    }
    if (out) out->seconds = secondsSince(t0);
    return out;
}

Result<Solution> solveAdaptive(Model& model, const SolveOptions& options, int passes, double threshold) {
    auto visibility = std::make_unique<Visibility>(model);
    auto solution = solve(model, *visibility, options);
    // Without a minimum area: each pass may split once more than the last (4^passes finer).
    double smallest = std::numeric_limits<double>::infinity();
    for (const Element& e : model.elements) smallest = std::min(smallest, e.area);
    const double minimum = options.minArea > 0 ? options.minArea : smallest / std::pow(4.0, passes) * 0.999;
    for (int pass = 0; pass < passes && solution; ++pass) {
        double mean = 0, area = 0;
        for (std::size_t e = 0; e < model.size(); ++e) {
            mean += luminance(solution->displayed(e, model)) * model.elements[e].area;
            area += model.elements[e].area;
        }
        mean /= area;
        // Edge neighbours on the same surface.
        std::unordered_map<std::uint64_t, std::uint32_t> firstOnEdge;
        std::vector<char> split(model.size(), 0);
        const auto lum = [&](std::size_t e) { return luminance(solution->displayed(e, model)); };
        for (std::uint32_t e = 0; e < model.size(); ++e) {
            const auto& v = model.elements[e].v;
            for (int k = 0; k < 3; ++k) {
                std::uint32_t a = v[static_cast<std::size_t>(k)], b = v[static_cast<std::size_t>((k + 1) % 3)];
                if (a > b) std::swap(a, b);
                const std::uint64_t key = (static_cast<std::uint64_t>(a) << 32) | b;
                auto [it, fresh] = firstOnEdge.try_emplace(key, e);
                if (fresh) continue;
                const std::uint32_t f = it->second;
                if (std::abs(lum(e) - lum(f)) > threshold * mean) split[e] = split[f] = 1;
            }
        }
        std::vector<std::uint32_t> marked;
        for (std::uint32_t e = 0; e < model.size(); ++e) {
            if (!split[e]) continue;
            if (model.elements[e].area > minimum) marked.push_back(e);
        }
        if (marked.empty()) break;
        if (options.memoryBudgetBytes > 0 && modelBytes(model.size() + 3 * marked.size()) > options.memoryBudgetBytes)
            return Result<Solution>::failure("adaptive subdivision would need about " +
                                             volume::formatBytes(modelBytes(model.size() + 3 * marked.size())) + ", beyond the memory budget: fewer passes, a larger threshold or a larger budget");
        splitElements(model, marked);
        visibility = std::make_unique<Visibility>(model);
        solution = solve(model, *visibility, options);
    }
    return solution;
}

}  // namespace isolab::radiosity
