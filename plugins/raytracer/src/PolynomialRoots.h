#pragma once
/// @file PolynomialRoots.h
/// @brief Real roots of a polynomial on an interval, robustly: the roots of p are separated by those
/// of p′ (Rolle), so recursing on the derivatives splits [lo, hi] into pieces where p is monotone,
/// and each sign change is then bracketed and solved by safeguarded Newton (bisection fallback).
/// Used for the torus quartic (course notes 3.3.4) instead of Ferrari's closed form, which loses
/// digits at grazing angles and speckles the image.

#include <vector>

namespace isolab::raytracer {

/// Roots of Σ coefficients[i] xⁱ (ascending powers, degree = size − 1 <= 8) in (lo, hi), sorted:
/// the points where p changes sign. Even-multiplicity roots (p touching zero: a tangent ray) are
/// not reported, so a solid's crossings keep alternating entering/leaving.
std::vector<double> polynomialRoots(const std::vector<double>& coefficients, double lo, double hi);

/// The same without heap allocation: @p count coefficients (<= 9), the roots written to @p roots
/// (room for count − 1); returns how many. At most @p maxRoots (the smallest ones) are solved.
int polynomialRoots(const double* coefficients, int count, double lo, double hi, double* roots, int maxRoots = 8);

/// Evaluates Σ c[i] xⁱ (@p count coefficients) by Horner's rule.
double evaluatePolynomial(const double* c, int count, double x);

/// Evaluates Σ c[i] xⁱ by Horner's rule.
double evaluatePolynomial(const std::vector<double>& c, double x);

}  // namespace isolab::raytracer
