#include "isolab/geom/SubdivisionCurve.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace isolab::geom {

namespace {

std::string formatMiB(std::size_t bytes) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
    return text;
}

/// Equation (115) for new point j of a closed polyline (indices of the old points wrap) or an
/// open one (the caller keeps j where the whole window lies on it). Computed as an affine
/// combination around the first term so that the result does not depend on the origin.
Point3 maskPoint(const std::vector<Point3>& p, const CurveSubdivisionMask& mask, long long j) {
    const long long n = static_cast<long long>(p.size());
    // k with first <= 2k - j <= last.
    const auto floorHalf = [](long long x) { return x >= 0 ? x / 2 : -((1 - x) / 2); };
    const long long kFrom = -floorHalf(-(j + mask.first));  // ceil((j + first) / 2)
    const long long kTo = floorHalf(j + mask.last());
    const auto at = [&](long long k) -> const Point3& { return p[static_cast<std::size_t>(((k % n) + n) % n)]; };
    const Point3& base = at(kFrom);
    Vector3 offset;
    for (long long k = kFrom; k <= kTo; ++k) {
        const double a = mask.alpha[static_cast<std::size_t>(2 * k - j - mask.first)];
        if (a != 0) offset += (at(k) - base) * a;
    }
    return base + offset;
}

std::vector<Point3> maskStepClosed(const std::vector<Point3>& p, const CurveSubdivisionMask& mask) {
    std::vector<Point3> out(2 * p.size());
    for (std::size_t j = 0; j < out.size(); ++j) out[j] = maskPoint(p, mask, static_cast<long long>(j));
    return out;
}

/// The j in [-1 - first, 2n - 1 - last]: those whose window of old points lies on the polyline.
std::vector<Point3> maskStepOpen(const std::vector<Point3>& p, const CurveSubdivisionMask& mask) {
    const long long n = static_cast<long long>(p.size());
    std::vector<Point3> out;
    for (long long j = -1 - mask.first; j <= 2 * n - 1 - mask.last(); ++j) out.push_back(maskPoint(p, mask, j));
    return out;
}

Point3 midpoint(const Point3& a, const Point3& b) { return lerp(a, b, 0.5); }

/// One step with the scheme's end rules (see the header).
std::vector<Point3> refineOnce(const std::vector<Point3>& p, const CurveSubdivisionOptions& o, const CurveSubdivisionMask& mask) {
    if (o.closed) return maskStepClosed(p, mask);
    const std::size_t n = p.size();
    switch (o.scheme) {
    case CurveScheme::Chaikin:
    case CurveScheme::CubicBSpline: {
        // Chaikin: endpoints kept, every edge cut. Cubic: endpoints kept, the window rule gives
        // the first and last midpoints and the interior vertices (1, 6, 1) / 8.
        std::vector<Point3> out;
        out.reserve(2 * n);
        out.push_back(p.front());
        const std::vector<Point3> inner = maskStepOpen(p, mask);
        out.insert(out.end(), inner.begin(), inner.end());
        out.push_back(p.back());
        return out;
    }
    case CurveScheme::FourPoint: {
        const double w = o.tension;
        const auto at = [&](long long k) -> Point3 {
            if (k < 0) return p[0] + (p[0] - p[1]);  // phantom 2 P0 - P1
            if (k >= static_cast<long long>(n)) return p[n - 1] + (p[n - 1] - p[n - 2]);
            return p[static_cast<std::size_t>(k)];
        };
        std::vector<Point3> out;
        out.reserve(2 * n - 1);
        for (std::size_t i = 0; i + 1 < n; ++i) {
            const auto k = static_cast<long long>(i);
            const Point3 a = at(k - 1), b = at(k), c = at(k + 1), d = at(k + 2);
            out.push_back(b);
            out.push_back(b + ((c - b) * (0.5 + w) + (a - b) * -w + (d - b) * -w));
        }
        out.push_back(p.back());
        return out;
    }
    case CurveScheme::Mask: return maskStepOpen(p, mask);
    }
    return {};
}

/// Points after one step from @p n points (no overflow: the callers stop early).
std::size_t nextCount(std::size_t n, const CurveSubdivisionOptions& o, const CurveSubdivisionMask& mask) {
    if (o.closed) return 2 * n;
    switch (o.scheme) {
    case CurveScheme::Chaikin: return 2 * n;
    case CurveScheme::CubicBSpline:
    case CurveScheme::FourPoint: return 2 * n - 1;
    case CurveScheme::Mask: {
        const auto length = static_cast<std::size_t>(mask.alpha.size());
        return 2 * n + 2 > length ? 2 * n + 2 - length : 0;
    }
    }
    return 0;
}

Result<CurveSubdivisionMask> schemeMask(const CurveSubdivisionOptions& o) {
    using R = Result<CurveSubdivisionMask>;
    switch (o.scheme) {
    case CurveScheme::Chaikin: return pascalMask(2);
    case CurveScheme::CubicBSpline: return pascalMask(3);
    case CurveScheme::FourPoint:
        if (!(o.tension >= 0 && o.tension < kFourPointMaxTension))
            return R::failure("four-point tension " + std::to_string(o.tension) +
                              " is outside [0, 0.1545), where the scheme is C1 (Dyn, Levin, Gregory)");
        return fourPointMask(o.tension);
    case CurveScheme::Mask: {
        const Status valid = checkCurveMask(o.mask);
        if (!valid) return R::failureFrom(valid);
        return o.mask;
    }
    }
    return R::failure("unknown curve scheme");
}

/// The point count after each level (counts[0] = pointCount), stopping past @p limit.
Result<std::vector<std::size_t>> levelCounts(std::size_t pointCount, const CurveSubdivisionOptions& o,
                                             const CurveSubdivisionMask& mask, std::size_t limit) {
    using R = Result<std::vector<std::size_t>>;
    if (o.levels < 0) return R::failure("levels " + std::to_string(o.levels) + " is negative");
    const std::size_t minimum = o.closed ? 3 : 2;
    if (pointCount < minimum)
        return R::failure(std::string(o.closed ? "a closed" : "an open") + " polyline needs at least " +
                          std::to_string(minimum) + " points (it has " + std::to_string(pointCount) + ")");
    std::vector<std::size_t> counts{pointCount};
    for (int level = 1; level <= o.levels && counts.back() <= limit; ++level) {
        const std::size_t next = nextCount(counts.back(), o, mask);
        if (next < 2)
            return R::failure("the open polyline of " + std::to_string(counts.back()) + " points is too short for the mask of " +
                              std::to_string(mask.alpha.size()) + " coefficients (level " + std::to_string(level) + " would have " +
                              std::to_string(next) + " points)");
        counts.push_back(next);
    }
    return counts;
}

}  // namespace

CurveSubdivisionMask pascalMask(int degree) {
    ISOLAB_CHECK(degree >= 1 && degree <= 16);
    CurveSubdivisionMask mask;
    mask.first = -((degree + 1) / 2);
    double c = 1;  // binomial(degree + 1, i)
    const double scale = std::ldexp(1.0, -degree);
    for (int i = 0; i <= degree + 1; ++i) {
        mask.alpha.push_back(c * scale);
        c = c * (degree + 1 - i) / (i + 1);
    }
    return mask;
}

CurveSubdivisionMask fourPointMask(double tension) {
    const double w = tension;
    return {{-w, 0, 0.5 + w, 1, 0.5 + w, 0, -w}, -3};
}

Status checkCurveMask(const CurveSubdivisionMask& mask) {
    if (mask.alpha.empty()) return Status::failure("the subdivision mask is empty");
    if (mask.first < -1000000 || mask.first > 1000000) return Status::failure("the mask's first index " + std::to_string(mask.first) + " is out of range");
    double sums[2] = {0, 0};
    for (std::size_t i = 0; i < mask.alpha.size(); ++i) {
        const double a = mask.alpha[i];
        if (!std::isfinite(a)) return Status::failure("mask coefficient alpha_" + std::to_string(mask.first + static_cast<int>(i)) + " is not finite");
        const int index = mask.first + static_cast<int>(i);
        sums[((index % 2) + 2) % 2] += a;
    }
    for (int parity = 0; parity < 2; ++parity) {
        if (std::abs(sums[parity] - 1) > 1e-9) {
            char text[200];
            std::snprintf(text, sizeof text,
                          "the %s sub-mask (the alpha_j with %s j) sums to %.9g, not 1: the rule would not be affine (it would "
                          "depend on the origin; course notes 3.1.2)",
                          parity == 0 ? "even" : "odd", parity == 0 ? "even" : "odd", sums[parity]);
            return Status::failure(text);
        }
    }
    return Ok{};
}

Result<std::size_t> curveSubdivisionPointCount(std::size_t pointCount, const CurveSubdivisionOptions& options) {
    using R = Result<std::size_t>;
    const auto mask = schemeMask(options);
    if (!mask) return R::failureFrom(mask);
    const auto counts = levelCounts(pointCount, options, *mask, std::numeric_limits<std::size_t>::max() / 4);
    if (!counts) return R::failureFrom(counts);
    if (counts->size() != static_cast<std::size_t>(options.levels) + 1)
        return R::failure("the result of " + std::to_string(options.levels) + " levels has too many points to count");
    return counts->back();
}

Result<std::vector<Point3>> subdivideCurve(const std::vector<Point3>& points, const CurveSubdivisionOptions& options) {
    using R = Result<std::vector<Point3>>;
    const auto mask = schemeMask(options);
    if (!mask) return R::failureFrom(mask);
    for (std::size_t i = 0; i < points.size(); ++i)
        if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y) || !std::isfinite(points[i].z))
            return R::failure("coordinates are not finite", "point " + std::to_string(i));
    // Check the size of every level before computing any.
    const std::size_t pointLimit = options.maxPoints ? options.maxPoints : std::numeric_limits<std::size_t>::max() / 64;
    const auto counts = levelCounts(points.size(), options, *mask, pointLimit);
    if (!counts) return R::failureFrom(counts);
    const int reached = static_cast<int>(counts->size()) - 1;
    if (counts->back() > pointLimit)
        return R::failure("level " + std::to_string(reached) + " would have " + std::to_string(counts->back()) + " points, over the limit of " +
                          std::to_string(pointLimit) + " (" + std::to_string(options.levels) + " levels asked)");
    if (options.memoryBudgetBytes) {
        std::size_t peak = 0;
        for (std::size_t l = 1; l < counts->size(); ++l) peak = std::max(peak, ((*counts)[l] + (*counts)[l - 1]) * sizeof(Point3));
        if (peak > options.memoryBudgetBytes)
            return R::failure(std::to_string(options.levels) + " levels of curve subdivision need " + formatMiB(peak) + " (" +
                              std::to_string(counts->back()) + " points), over the budget of " + formatMiB(options.memoryBudgetBytes));
    }
    std::vector<Point3> current = points;
    for (int level = 0; level < options.levels; ++level) current = refineOnce(current, options, *mask);
    ISOLAB_CHECK(current.size() == counts->back());
    return current;
}

Result<CurveLimit> curveLimit(const std::vector<Point3>& points, const CurveSubdivisionOptions& options) {
    using R = Result<CurveLimit>;
    if (options.scheme != CurveScheme::Chaikin && options.scheme != CurveScheme::CubicBSpline)
        return R::failure("closed-form limit points exist here for the Chaikin and cubic B-spline schemes only");
    CurveSubdivisionOptions none = options;
    none.levels = 0;
    const auto checked = subdivideCurve(points, none);  // point count and coordinates
    if (!checked) return R::failureFrom(checked);
    const std::size_t n = points.size();
    const auto at = [&](std::size_t i) -> const Point3& { return points[i % n]; };
    CurveLimit limit;
    const auto add = [&](const Point3& p, const Vector3& t) {
        limit.positions.push_back(p);
        limit.tangents.push_back(normalized(t));
    };
    if (options.scheme == CurveScheme::CubicBSpline) {
        // The uniform cubic B-spline at the knot of P_i: (1, 4, 1) / 6, derivative (P_{i+1} - P_{i-1}) / 2.
        for (std::size_t i = 0; i < n; ++i) {
            if (!options.closed && (i == 0 || i == n - 1)) {
                add(points[i], i == 0 ? points[1] - points[0] : points[n - 1] - points[n - 2]);
                continue;
            }
            const Point3& a = at(i + n - 1);
            const Point3& b = at(i);
            const Point3& c = at(i + 1);
            add(b + ((a - b) + (c - b)) / 6.0, c - a);
        }
    } else {
        // The uniform quadratic B-spline at its knots: the edge midpoints, tangent along the edge.
        if (!options.closed) add(points[0], points[1] - points[0]);
        const std::size_t edges = options.closed ? n : n - 1;
        for (std::size_t i = 0; i < edges; ++i) add(midpoint(at(i), at(i + 1)), at(i + 1) - at(i));
        if (!options.closed) add(points[n - 1], points[n - 1] - points[n - 2]);
    }
    return limit;
}

}  // namespace isolab::geom
