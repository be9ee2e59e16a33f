#pragma once
// Shared inputs and measurements of the spline tests: a non-uniform rational cubic with a double
// knot, a rational surface, and the largest deviation between two parametric functions.
#include <algorithm>
#include <cmath>
#include <functional>

#include "isolab/geom/Nurbs.h"

namespace isolab::geom::test {

/// A degree-3 rational curve with non-uniform knots and a double interior knot (C1 there).
inline NurbsCurve wavyRationalCubic() {
    NurbsCurve c = bsplineCurve(3, {{0, 0, 0}, {1, 2, 0.5}, {2.5, 2.2, -0.3}, {4, 0.3, 1}, {5, -1, 0.2}, {6.5, 1, 0}, {7, 2.5, 1.5}, {8.2, 1, 0.4}},
                                {0, 0, 0, 0, 0.7, 1.5, 1.5, 2.6, 4, 4, 4, 4});
    c.weights = {1, 0.6, 2.1, 0.9, 1.4, 0.5, 1.8, 1};
    return c;
}

/// A degree (3, 2) rational surface of 6 x 5 control points over non-uniform knots.
inline NurbsSurface wavyRationalSurface() {
    NurbsSurface s;
    s.degreeU = 3;
    s.degreeV = 2;
    s.countU = 6;
    s.countV = 5;
    s.knotsU = {0, 0, 0, 0, 0.3, 0.75, 1, 1, 1, 1};
    s.knotsV = {0, 0, 0, 0.4, 0.6, 1, 1, 1};
    for (int i = 0; i < s.countU; ++i)
        for (int j = 0; j < s.countV; ++j) {
            s.points.push_back({double(i), double(j) + 0.3 * std::sin(i), 0.5 * std::cos(1.3 * i + 0.7 * j)});
            s.weights.push_back(1.0 + 0.4 * std::sin(2.0 * i + 3.0 * j));
        }
    return s;
}

/// max over @p samples parameters in [a, b] of f(t).
inline double maxOver(double a, double b, int samples, const std::function<double(double)>& f) {
    double m = 0;
    for (int k = 0; k <= samples; ++k) m = std::max(m, f(a + (b - a) * k / samples));
    return m;
}

}  // namespace isolab::geom::test
