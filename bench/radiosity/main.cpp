// bench_radiosity: what solving the radiosity equation costs as the model grows, progressive
// refinement (shooting; Cohen, Chen, Wallace and Greenberg 1988) against hierarchical radiosity
// (Hanrahan, Salzman and Aupperle 1991), on the published Cornell box with its front open.
//   - models of about 10^3, 10^4 and 10^5 elements, and 3 10^3 (conforming refinement of the
//     patches to a maximum edge length);
//   - progressive: solve() with SolverMethod::Progressive to a residual (unshot power) of 1 %,
//     ray-cast form factors; a run that would pass the time cap is given as many shots as fit in
//     it (measured from a short probe), runs once and reports the residual and shots it reached;
//   - substructured progressive: the same with SolveOptions::substructure, the patches (input
//     triangles) shooting to the elements (Cohen et al. 1986), under the same cap;
//   - hierarchical: solve() with SolverMethod::Hierarchical to a residual of 1 %, with the solver's
//     defaults (BF threshold 0.1 of the mean source radiosity, minArea a quarter of the mean
//     element), so its leaves follow the elements where light arrives strongly (both printed), and
//     every element gathers through the links with its own centre;
//   - medians of --runs runs (3) on --threads threads (2), the model and its BVH built once per
//     size and not timed; then the least-squares exponent of time against n (log-log) for each
//     method, over the sizes it converged at.
// Prints a table. The machine is shared: the medians, not single runs, are the figures.
//
//   bench_radiosity [--runs N] [--threads N] [--cap SECONDS] [--sizes 1e3,3e3,1e4,1e5]
//                   [--method all|progressive|substructured|hierarchical] [--bf-epsilon E] [--calibrate]
//
// --bf-epsilon sets hierarchical's BF threshold (default the solver's, 0.1); --calibrate prints,
// for each size, the element count and hierarchical's leaves, links and time at a few thresholds.
// Exit codes: 0 done, 1 a solve failed, 2 bad arguments.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "BenchTiming.h"
#include "CornellBox.h"
#include "Solver.h"

using namespace isolab;
using namespace isolab::radiosity;

namespace {

/// One model size: its element size.
struct Size {
    const char* name;
    double maxElementSize;  ///< mm
};

// The element sizes give 840, 3360, 12608 and 102912 elements (the conforming refinement halves
// edges, so the counts step by about 4). 3e3 is there for the progressive fit: at 1e4 it passes a
// minute.
const Size kSizes[] = {{"1e3", 100}, {"3e3", 52}, {"1e4", 34}, {"1e5", 11}};

struct Options {
    int runs = 3;
    int threads = 2;
    double capSeconds = 60;
    std::vector<std::string> sizes{"1e3", "3e3", "1e4", "1e5"};
    bool progressive = true, substructured = true, hierarchical = true, calibrate = false;
    double bfEpsilon = SolveOptions{}.bfEpsilon;
};

struct Measure {
    double seconds = 0;  ///< median
    double residual = 0;
    int iterations = 0;
    bool converged = false;
    std::size_t leaves = 0, links = 0;
};

SolveOptions optionsFor(SolverMethod method, double bfEpsilon, int threads) {
    SolveOptions o;
    o.method = method;
    o.tolerance = 0.01;
    o.threads = threads;
    o.bfEpsilon = bfEpsilon;
    return o;
}

/// The median of @p runs solves, with the figures of the median run.
std::optional<Measure> measure(const Model& model, const Visibility& visibility, const SolveOptions& options, int runs) {
    std::vector<Measure> all;
    for (int r = 0; r < runs; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        const Result<Solution> solution = solve(model, visibility, options);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (!solution) {
            std::fprintf(stderr, "bench_radiosity: %s\n", solution.errorText().c_str());
            return std::nullopt;
        }
        all.push_back({s, solution->residual, solution->iterations, solution->converged, solution->leaves, solution->links});
        if (!solution->converged) break;  // capped: the time is the cap, once is enough
    }
    // The median run (BenchTiming.h's median, keeping the run's other figures with its time).
    std::vector<double> seconds;
    for (const Measure& m : all) seconds.push_back(m.seconds);
    const double median = isolab::bench::median(seconds);
    return *std::find_if(all.begin(), all.end(), [&](const Measure& m) { return m.seconds == median; });
}

/// Progressive within the cap: a probe of a few shots gives the time per shot; a run expected to
/// pass the cap gets the shots that fit.
std::optional<Measure> measureProgressive(const Model& model, const Visibility& visibility, const Options& o, bool substructure) {
    SolveOptions options = optionsFor(SolverMethod::Progressive, o.bfEpsilon, o.threads);
    options.substructure = substructure;
    options.maxIterations = 64;
    auto probe = solve(model, visibility, options);
    if (!probe) {
        std::fprintf(stderr, "bench_radiosity: %s\n", probe.errorText().c_str());
        return std::nullopt;
    }
    const double perShot = probe->seconds / std::max(1, probe->iterations);
    options.maxIterations = static_cast<int>(std::clamp(o.capSeconds / perShot, 64.0, 2e9));
    return measure(model, visibility, options, o.runs);
}

double logLogSlope(const std::vector<double>& x, const std::vector<double>& y) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = static_cast<double>(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
        const double lx = std::log(x[i]), ly = std::log(y[i]);
        sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

std::optional<Options> parse(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
        if (a == "--calibrate") {
            o.calibrate = true;
        } else if (a == "--runs" || a == "--threads" || a == "--cap" || a == "--sizes" || a == "--method" || a == "--bf-epsilon") {
            const char* v = value();
            if (!v) return std::nullopt;
            if (a == "--runs") o.runs = std::max(1, std::atoi(v));
            if (a == "--threads") o.threads = std::atoi(v);
            if (a == "--cap") o.capSeconds = std::atof(v);
            if (a == "--bf-epsilon") {
                o.bfEpsilon = std::atof(v);
                if (!(o.bfEpsilon >= 0)) return std::nullopt;
            }
            if (a == "--method") {
                const std::string m = v;
                if (m != "all" && m != "progressive" && m != "substructured" && m != "hierarchical") return std::nullopt;
                o.progressive = m == "all" || m == "progressive";
                o.substructured = m == "all" || m == "substructured";
                o.hierarchical = m == "all" || m == "hierarchical";
            }
            if (a == "--sizes") {
                o.sizes.clear();
                std::stringstream list(v);
                for (std::string s; std::getline(list, s, ',');) o.sizes.push_back(s);
            }
        } else {
            return std::nullopt;
        }
    }
    return o;
}

void calibrate(const Size& size, const Model& model, const Visibility& visibility, int threads) {
    std::printf("%s: %zu elements (max edge %g mm, mean area %.0f mm^2)\n", size.name, model.size(), size.maxElementSize,
                [&] {
                    double a = 0;
                    for (const Element& e : model.elements) a += e.area;
                    return a / static_cast<double>(model.size());
                }());
    for (double eps : {0.4, 0.2, 0.1, 0.05, 0.025}) {
        auto solution = solve(model, visibility, optionsFor(SolverMethod::Hierarchical, eps, threads));
        if (!solution) continue;
        std::printf("  bfEpsilon %-6g leaves %8zu links %9zu  %.2f s\n", eps, solution->leaves, solution->links, solution->seconds);
    }
}

}  // namespace

int main(int argc, char** argv) {
    const auto options = parse(argc, argv);
    if (!options) {
        std::fprintf(stderr, "usage: bench_radiosity [--runs N] [--threads N] [--cap SECONDS] [--sizes 1e3,3e3,1e4,1e5] "
                             "[--method all|progressive|substructured|hierarchical] [--bf-epsilon E] [--calibrate]\n");
        return 2;
    }
    struct Row {
        Size size;
        std::size_t elements;
        std::optional<Measure> progressive, substructured, hierarchical;
    };
    std::vector<Row> rows;
    for (const std::string& name : options->sizes) {
        const Size* size = nullptr;
        for (const Size& s : kSizes)
            if (name == s.name) size = &s;
        if (!size) {
            std::fprintf(stderr, "bench_radiosity: no size %s (1e3, 3e3, 1e4, 1e5)\n", name.c_str());
            return 2;
        }
        auto model = buildModel(cornellBox(), {}, {.maxElementSize = size->maxElementSize});
        if (!model) {
            std::fprintf(stderr, "bench_radiosity: %s\n", model.errorText().c_str());
            return 1;
        }
        const Visibility visibility(*model);
        if (options->calibrate) {
            calibrate(*size, *model, visibility, options->threads);
            continue;
        }
        Row row{*size, model->size(), std::nullopt, std::nullopt, std::nullopt};
        if (options->hierarchical) {
            row.hierarchical = measure(*model, visibility, optionsFor(SolverMethod::Hierarchical, options->bfEpsilon, options->threads), options->runs);
            if (!row.hierarchical) return 1;
        }
        if (options->substructured) {
            row.substructured = measureProgressive(*model, visibility, *options, true);
            if (!row.substructured) return 1;
        }
        if (options->progressive) {
            row.progressive = measureProgressive(*model, visibility, *options, false);
            if (!row.progressive) return 1;
        }
        rows.push_back(row);
        std::fflush(stdout);
    }
    if (options->calibrate) return 0;

    std::printf("Cornell box (open front), residual 1 %%, %d threads, median of %d runs, progressive capped at %.0f s\n", options->threads,
                options->runs, options->capSeconds);
    std::printf("%-5s %9s | %12s %10s %8s %8s | %12s %10s %6s | %12s %9s %10s %6s\n", "size", "elements", "progressive", "residual", "shots", "",
                "substructured", "residual", "shots", "hierarchical", "leaves", "links", "sweeps");
    std::vector<double> pn, pt, sn, st, hn, ht;
    for (const Row& r : rows) {
        std::printf("%-5s %9zu |", r.size.name, r.elements);
        if (r.progressive) {
            const Measure& m = *r.progressive;
            std::printf(" %10.3f s %10.4f %8d %8s |", m.seconds, m.residual, m.iterations, m.converged ? "" : "(capped)");
            if (m.converged) pn.push_back(static_cast<double>(r.elements)), pt.push_back(m.seconds);
        } else {
            std::printf(" %12s %10s %8s %8s |", "-", "", "", "");
        }
        if (r.substructured) {
            const Measure& m = *r.substructured;
            std::printf(" %10.3f s %10.4f %6d%s |", m.seconds, m.residual, m.iterations, m.converged ? "" : " (capped)");
            if (m.converged) sn.push_back(static_cast<double>(r.elements)), st.push_back(m.seconds);
        } else {
            std::printf(" %12s %10s %6s |", "-", "", "");
        }
        if (r.hierarchical) {
            const Measure& m = *r.hierarchical;
            std::printf(" %10.3f s %9zu %10zu %6d%s\n", m.seconds, m.leaves, m.links, m.iterations, m.converged ? "" : " (not converged)");
            if (m.converged) hn.push_back(static_cast<double>(r.elements)), ht.push_back(m.seconds);
        } else {
            std::printf(" %12s\n", "-");
        }
    }
    const auto exponent = [](const char* name, const std::vector<double>& n, const std::vector<double>& t) {
        if (n.size() >= 2) std::printf("time ~ n^%.2f for %s (%zu sizes)\n", logLogSlope(n, t), name, n.size());
        else std::printf("time ~ n^? for %s: converged at %zu size(s), no fit\n", name, n.size());
    };
    exponent("progressive", pn, pt);
    exponent("substructured progressive", sn, st);
    exponent("hierarchical", hn, ht);
    return 0;
}
