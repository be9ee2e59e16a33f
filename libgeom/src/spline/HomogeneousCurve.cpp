// Knot insertion, refinement, decomposition, removal and degree elevation on the homogeneous form
// (The NURBS Book chapter 5: A5.1, A5.4, A5.6, A5.8; Bezier elevation eq. 5.36).
#include "spline/HomogeneousCurve.h"

#include <algorithm>
#include <cmath>

#include "isolab/geom/BSplineBasis.h"

namespace isolab::geom::detail {

namespace {
std::size_t z(int i) { return static_cast<std::size_t>(i); }
}  // namespace

HCurve toHomogeneous(const NurbsCurve& curve) {
    HCurve h{curve.degree, curve.knots, {}};
    h.Pw.resize(curve.points.size());
    for (std::size_t i = 0; i < curve.points.size(); ++i) h.Pw[i] = HomogeneousPoint::weighted(curve.points[i], curve.weights[i]);
    return h;
}

NurbsCurve fromHomogeneous(const HCurve& h) {
    NurbsCurve c;
    c.degree = h.p;
    c.knots = h.U;
    c.points.resize(h.Pw.size());
    c.weights.resize(h.Pw.size());
    for (std::size_t i = 0; i < h.Pw.size(); ++i) {
        c.points[i] = h.Pw[i].projected();
        c.weights[i] = h.Pw[i].w;
    }
    return c;
}

int multiplicity(const std::vector<double>& U, double u) { return static_cast<int>(std::count(U.begin(), U.end(), u)); }

HCurve insertToMultiplicity(const HCurve& h, double u, int target) {
    const int s = multiplicity(h.U, u);
    const int r = target - s;
    if (r <= 0) return h;
    const int p = h.p;
    const int n = static_cast<int>(h.Pw.size()) - 1;
    // k: the last index with U[k] <= u (A5.1's span, also for u at a domain end).
    const int k = static_cast<int>(std::upper_bound(h.U.begin(), h.U.end(), u) - h.U.begin()) - 1;
    HCurve q{p, {}, {}};
    q.U.resize(h.U.size() + z(r));
    q.Pw.resize(h.Pw.size() + z(r));
    for (int i = 0; i <= k; ++i) q.U[z(i)] = h.U[z(i)];
    for (int i = 1; i <= r; ++i) q.U[z(k + i)] = u;
    for (int i = k + 1; i < static_cast<int>(h.U.size()); ++i) q.U[z(i + r)] = h.U[z(i)];
    for (int i = 0; i <= k - p; ++i) q.Pw[z(i)] = h.Pw[z(i)];
    for (int i = k - s; i <= n; ++i) q.Pw[z(i + r)] = h.Pw[z(i)];
    std::vector<HomogeneousPoint> R(z(p - s + 1));
    for (int i = 0; i <= p - s; ++i) R[z(i)] = h.Pw[z(k - p + i)];
    int L = k - p;
    for (int j = 1; j <= r; ++j) {
        L = k - p + j;
        for (int i = 0; i <= p - j - s; ++i) {
            const double alpha = (u - h.U[z(L + i)]) / (h.U[z(i + k + 1)] - h.U[z(L + i)]);
            R[z(i)] = R[z(i + 1)] * alpha + R[z(i)] * (1 - alpha);
        }
        q.Pw[z(L)] = R[0];
        q.Pw[z(k + r - j - s)] = R[z(p - j - s)];
    }
    for (int i = L + 1; i < k - s; ++i) q.Pw[z(i)] = R[z(i - L)];
    return q;
}

HCurve refine(const HCurve& h, const std::vector<double>& X) {
    if (X.empty()) return h;
    const int p = h.p;
    const int n = static_cast<int>(h.Pw.size()) - 1;
    const int m = n + p + 1;
    const int r = static_cast<int>(X.size()) - 1;
    const int a = findSpan(h.U, p, X.front());
    const int b = findSpan(h.U, p, X.back()) + 1;
    HCurve q{p, std::vector<double>(h.U.size() + X.size()), std::vector<HomogeneousPoint>(h.Pw.size() + X.size())};
    for (int j = 0; j <= a - p; ++j) q.Pw[z(j)] = h.Pw[z(j)];
    for (int j = b - 1; j <= n; ++j) q.Pw[z(j + r + 1)] = h.Pw[z(j)];
    for (int j = 0; j <= a; ++j) q.U[z(j)] = h.U[z(j)];
    for (int j = b + p; j <= m; ++j) q.U[z(j + r + 1)] = h.U[z(j)];
    int i = b + p - 1, k = b + p + r;
    for (int j = r; j >= 0; --j) {
        while (X[z(j)] <= h.U[z(i)] && i > a) {
            q.Pw[z(k - p - 1)] = h.Pw[z(i - p - 1)];
            q.U[z(k)] = h.U[z(i)];
            --k;
            --i;
        }
        q.Pw[z(k - p - 1)] = q.Pw[z(k - p)];
        for (int l = 1; l <= p; ++l) {
            const int ind = k - p + l;
            double alpha = q.U[z(k + l)] - X[z(j)];
            if (std::abs(alpha) == 0.0) q.Pw[z(ind - 1)] = q.Pw[z(ind)];
            else {
                alpha /= (q.U[z(k + l)] - h.U[z(i - p + l)]);
                q.Pw[z(ind - 1)] = q.Pw[z(ind - 1)] * alpha + q.Pw[z(ind)] * (1 - alpha);
            }
        }
        q.U[z(k)] = X[z(j)];
        --k;
    }
    return q;
}

HCurve leftOf(const HCurve& h, double u) {
    const int f = static_cast<int>(std::lower_bound(h.U.begin(), h.U.end(), u) - h.U.begin());  // first knot == u
    HCurve q{h.p, std::vector<double>(h.U.begin(), h.U.begin() + f), std::vector<HomogeneousPoint>(h.Pw.begin(), h.Pw.begin() + f)};
    q.U.insert(q.U.end(), z(h.p + 1), u);
    return q;
}

HCurve rightOf(const HCurve& h, double u) {
    const int f = static_cast<int>(std::lower_bound(h.U.begin(), h.U.end(), u) - h.U.begin());
    const int c = multiplicity(h.U, u);
    HCurve q{h.p, std::vector<double>(z(h.p + 1), u), std::vector<HomogeneousPoint>(h.Pw.begin() + (f + c - h.p - 1), h.Pw.end())};
    q.U.insert(q.U.end(), h.U.begin() + f + c, h.U.end());
    return q;
}

bool discontinuous(const std::vector<double>& U, int p) {
    for (std::size_t k = static_cast<std::size_t>(p) + 1; k + static_cast<std::size_t>(p) + 1 < U.size(); ++k)
        if (multiplicity(U, U[k]) > p && U[k] > U[static_cast<std::size_t>(p)] && U[k] < U[U.size() - static_cast<std::size_t>(p) - 1]) return true;
    return false;
}

bool clamped(const HCurve& h) {
    return multiplicity(h.U, h.U.front()) == h.p + 1 && multiplicity(h.U, h.U.back()) == h.p + 1;
}

HCurve clamp(const HCurve& h) {
    if (clamped(h)) return h;
    const double a = h.uMin(), b = h.uMax();
    HCurve q = insertToMultiplicity(h, a, h.p);
    q = rightOf(q, a);
    q = insertToMultiplicity(q, b, h.p);
    return leftOf(q, b);
}

std::vector<std::vector<HomogeneousPoint>> decompose(const HCurve& h, std::vector<std::pair<double, double>>* intervals) {
    const int p = h.p;
    const int m = static_cast<int>(h.U.size()) - 1;
    const auto& U = h.U;
    std::vector<std::vector<HomogeneousPoint>> Q;
    Q.emplace_back(h.Pw.begin(), h.Pw.begin() + p + 1);
    std::vector<double> alphas(z(p + 1));
    int a = p, b = p + 1;
    while (b < m) {
        const int i = b;
        while (b < m && U[z(b + 1)] == U[z(b)]) ++b;
        const int mult = b - i + 1;
        if (intervals) intervals->push_back({U[z(a)], U[z(b)]});
        auto& cur = Q.back();
        std::vector<HomogeneousPoint> next(z(p + 1));
        if (mult < p) {
            const double numer = U[z(b)] - U[z(a)];
            for (int j = p; j > mult; --j) alphas[z(j - mult - 1)] = numer / (U[z(a + j)] - U[z(a)]);
            const int r = p - mult;
            for (int j = 1; j <= r; ++j) {
                const int save = r - j, s = mult + j;
                for (int k = p; k >= s; --k) {
                    const double alpha = alphas[z(k - s)];
                    cur[z(k)] = cur[z(k)] * alpha + cur[z(k - 1)] * (1 - alpha);
                }
                if (b < m) next[z(save)] = cur[z(p)];
            }
        }
        if (b < m) {
            for (int k = std::max(0, p - mult); k <= p; ++k) next[z(k)] = h.Pw[z(b - p + k)];
            Q.push_back(std::move(next));
            a = b;
            ++b;
        }
    }
    if (intervals && intervals->size() < Q.size()) intervals->push_back({U[z(a)], U[z(m)]});
    return Q;
}

std::vector<HomogeneousPoint> elevateBezier(const std::vector<HomogeneousPoint>& bz, int t) {
    const int p = static_cast<int>(bz.size()) - 1;
    std::vector<HomogeneousPoint> out(z(p + t + 1));
    for (int i = 0; i <= p + t; ++i) {
        HomogeneousPoint s;
        for (int j = std::max(0, i - t); j <= std::min(p, i); ++j)
            s += bz[z(j)] * (binomial(p, j) * binomial(t, i - j) / binomial(p + t, i));
        out[z(i)] = s;
    }
    return out;
}

double homogeneousTolerance(const HCurve& h, double d) {
    double wmin = 1e300, pmax = 0;
    for (const auto& q : h.Pw) {
        wmin = std::min(wmin, q.w);
        pmax = std::max(pmax, length(q.projected().fromOrigin()));
    }
    return d * wmin / (1 + pmax);
}

int removeKnot(HCurve& h, double u, int num, double tol) {
    const int p = h.p;
    const int n = static_cast<int>(h.Pw.size()) - 1;
    const int m = n + p + 1;
    const int s = multiplicity(h.U, u);
    const int r = static_cast<int>(std::upper_bound(h.U.begin(), h.U.end(), u) - h.U.begin()) - 1;  // last u
    const int ord = p + 1;
    const int fout = (2 * r - s - p) / 2;
    int first = r - p, last = r - s;
    num = std::min(num, s);
    std::vector<HomogeneousPoint> temp(z(2 * p + 1));
    auto& Pw = h.Pw;
    const auto& U = h.U;
    int t = 0;
    for (; t < num; ++t) {
        const int off = first - 1;
        if (off < 0 || last + 1 > n) break;  // the knot's neighbourhood leaves the curve: not removable
        temp[0] = Pw[z(off)];
        temp[z(last + 1 - off)] = Pw[z(last + 1)];
        int i = first, j = last, ii = 1, jj = last - off;
        while (j - i > t) {
            const double alfi = (u - U[z(i)]) / (U[z(i + ord + t)] - U[z(i)]);
            const double alfj = (u - U[z(j - t)]) / (U[z(j + ord)] - U[z(j - t)]);
            temp[z(ii)] = (Pw[z(i)] - temp[z(ii - 1)] * (1 - alfi)) * (1 / alfi);
            temp[z(jj)] = (Pw[z(j)] - temp[z(jj + 1)] * alfj) * (1 / (1 - alfj));
            ++i; ++ii; --j; --jj;
        }
        bool removable = false;
        if (j - i < t) removable = length4(temp[z(ii - 1)] - temp[z(jj + 1)]) <= tol;
        else {
            const double alfi = (u - U[z(i)]) / (U[z(i + ord + t)] - U[z(i)]);
            removable = length4(Pw[z(i)] - (temp[z(ii + t + 1)] * alfi + temp[z(ii - 1)] * (1 - alfi))) <= tol;
        }
        if (!removable) break;
        i = first;
        j = last;
        while (j - i > t) {
            Pw[z(i)] = temp[z(i - off)];
            Pw[z(j)] = temp[z(j - off)];
            ++i;
            --j;
        }
        --first;
        ++last;
    }
    if (t == 0) return 0;
    for (int k = r + 1; k <= m; ++k) h.U[z(k - t)] = h.U[z(k)];
    h.U.resize(h.U.size() - z(t));
    int j = fout, i = j;
    for (int k = 1; k < t; ++k) {
        if (k % 2 == 1) ++i;
        else --j;
    }
    for (int k = i + 1; k <= n; ++k) Pw[z(j++)] = Pw[z(k)];
    Pw.resize(Pw.size() - z(t));
    return t;
}

HCurve elevate(const HCurve& h0, int t) {
    if (t <= 0) return h0;
    const HCurve h = clamp(h0);
    std::vector<std::pair<double, double>> spans;
    const auto segments = decompose(h, &spans);
    const int p = h.p, ph = p + t;
    HCurve e{ph, std::vector<double>(z(ph + 1), spans.front().first), {}};
    for (std::size_t s = 0; s < segments.size(); ++s) {
        const auto up = elevateBezier(segments[s], t);
        e.Pw.insert(e.Pw.end(), up.begin() + (s == 0 ? 0 : 1), up.end());
        e.U.insert(e.U.end(), z(s + 1 == segments.size() ? ph + 1 : ph), spans[s].second);
    }
    // Back to the original continuity: each interior knot of multiplicity s had C^{p−s}, which
    // the elevated curve keeps with multiplicity s + t; the extra p − s copies are removable.
    double extent = 0;
    for (const auto& q : e.Pw) extent = std::max(extent, length(q.projected().fromOrigin()));
    const double tol = homogeneousTolerance(e, 1e-9 * (1 + extent));
    for (std::size_t s = 0; s + 1 < spans.size(); ++s) {
        const double u = spans[s].second;
        removeKnot(e, u, p - multiplicity(h.U, u), tol);
    }
    return e;
}

}  // namespace isolab::geom::detail
