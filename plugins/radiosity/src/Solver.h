#pragma once
/// @file Solver.h
/// @brief Solving the radiosity equation B_i = E_i + rho_i sum_j F_ij B_j (course notes 9.1) over
/// the model's elements: Jacobi, Gauss-Seidel and Southwell iterations on the form factor matrix,
/// progressive refinement (shooting, Cohen, Chen, Wallace and Greenberg 1988) with the ambient
/// term, hierarchical radiosity (Hierarchical.h), and a direct solve (Eigen's LU) for checking.
/// Point sources enter as the source term E'_i = E_i + rho_i H_i (their direct irradiance, with
/// shadows), so every method solves the same system.
///
/// The residual: the power-weighted norm sum_i A_i |E'_i + rho_i sum_j F_ij B_j - B_i| (the
/// channel with the largest) over the total source power sum_i A_i E'_i; progressive refinement
/// reports its unshot power over the same total, which bounds it.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "FormFactors.h"
#include "RadiosityModel.h"
#include "Visibility.h"

namespace isolab::radiosity {

enum class SolverMethod { Jacobi, GaussSeidel, Southwell, Progressive, Hierarchical, Direct };
const char* solverMethodName(SolverMethod method);
std::optional<SolverMethod> solverMethodFromName(const std::string& name);

struct SolveOptions {
    SolverMethod method = SolverMethod::Hierarchical;
    /// Element-to-element form factors: from element i's centre to element j (ray cast with
    /// visibility, the hemicube at i's centre, or analytic point-to-triangle times the ray-cast
    /// visibility fraction).
    FormFactorMethod formFactors = FormFactorMethod::RayCast;
    double tolerance = 0.01;  ///< stop at this residual (see above)
    int maxIterations = 0;    ///< sweeps (Jacobi, Gauss-Seidel), or shots (Southwell, progressive); 0: a default
    int raySamples = 4;       ///< ray cast: points on the source element per pair
    int hemicubeResolution = 128;
    bool ambient = true;      ///< progressive: add the ambient term to what is displayed
    /// Progressive: shoot from the patches (the surfaces' input triangles) to the elements
    /// (substructuring, Cohen et al. 1986): shots a few times the patches, not the elements, each
    /// with 4 raySamples rays per element; the patches' own detail is not re-emitted.
    bool substructure = false;
    /// Hierarchical: refine a link i <- j while B_j F_ij (the radiosity it brings, HSA's BF
    /// criterion) exceeds this fraction of the model's mean source radiosity (source power over
    /// area), and its larger end is larger than minArea (mm^2; 0: the model's mean element area / 4,
    /// so that leaves go one level below the elements where the light changes and no further).
    double bfEpsilon = 0.1;
    double minArea = 0;
    int visibilitySamples = 4;  ///< hierarchical: rays per link for its visibility fraction
    int threads = 0;            ///< 0: every core
    std::size_t memoryBudgetBytes = 0;  ///< refuse matrices or hierarchies estimated beyond it (0: none)
    /// Called now and then from the calling thread with the fraction done (by residual) and the
    /// residual; false cancels (solve then fails with a cancelled diagnostic).
    std::function<bool(double fraction, double residual)> progress;
};

struct Solution {
    std::string method;
    std::vector<Rgb> radiosity;  ///< B per element (progressive: without the ambient term)
    Rgb ambient;                 ///< progressive with ambient: rho_i * ambient is added for display
    std::vector<double> residuals;  ///< after each sweep / shot batch
    double residual = 1;
    int iterations = 0;
    bool converged = false;
    std::size_t formFactors = 0;  ///< form factors computed (matrix entries, shots x n, or links)
    std::size_t links = 0;        ///< hierarchical: links at the end
    std::size_t leaves = 0;       ///< hierarchical: leaf elements of the hierarchy
    /// Hierarchical: the leaves themselves (world triangles), their surfaces and radiosities, for
    /// views that show the adaptive refinement (T-junctions between levels).
    std::vector<Triangle> leafTriangles;
    std::vector<std::uint32_t> leafSurfaces;
    std::vector<Rgb> leafRadiosity;
    double seconds = 0;
    /// What a view shows for element @p e: B, plus the ambient term when there is one.
    Rgb displayed(std::size_t e, const Model& model) const { return radiosity[e] + model.reflectance(e) * ambient; }
};

/// Irradiance at @p p (normal @p n) straight from the model's point sources, with shadows.
Rgb directIrradiance(const Model& model, const Visibility& visibility, const Point3& p, const Vector3& n);
/// E'_i = E_i + rho_i H_i per element (H from directIrradiance at the centre).
std::vector<Rgb> sourceTerm(const Model& model, const Visibility& visibility, int threads = 0);

/// The dense form factor matrix, row i the form factors from element i to every element (float).
struct FormFactorMatrix {
    std::size_t n = 0;
    std::vector<float> f;  ///< n x n, row-major
    float at(std::size_t i, std::size_t j) const { return f[i * n + j]; }
};
std::size_t formFactorMatrixBytes(std::size_t elements);
/// Fails beyond the memory budget (saying the estimate) or when cancelled.
Result<FormFactorMatrix> formFactorMatrix(const Model& model, const Visibility& visibility, const SolveOptions& options);

/// The residual of @p b (see above) for the system of @p matrix and source @p source.
double residualOf(const Model& model, const FormFactorMatrix& matrix, const std::vector<Rgb>& source, const std::vector<Rgb>& b);

/// Solves by options.method. Fails for a model without light (no emission and no point source
/// reaching an element), beyond the memory budget, or when cancelled.
Result<Solution> solve(const Model& model, const Visibility& visibility, const SolveOptions& options);

/// Adaptive subdivision where radiosity changes fast (shadow boundaries, Cohen et al. 1986):
/// after each solve, the elements whose displayed luminance differs from an edge neighbour's (on
/// the same surface) by more than @p threshold times the model's mean luminance, and whose area is
/// above the minimum (options.minArea, else the smallest starting element's over 4^passes), are split into four
/// (neighbours as needed to stay conforming), and the model is solved again; up to @p passes
/// times. @p model is refined in place (on failure it may hold a refinement without its solve).
Result<Solution> solveAdaptive(Model& model, const SolveOptions& options, int passes, double threshold);

}  // namespace isolab::radiosity
