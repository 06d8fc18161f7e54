// Small dense polynomials in one variable (degree <= 8, the most RPnP needs) and their real roots.
#pragma once

#include <array>
#include <vector>

namespace imav::pnp {

// p(x) = sum_k c[k] x^k, k = 0..degree.
struct Polynomial {
  static constexpr int kMaxDegree = 8;
  std::array<double, kMaxDegree + 1> c{};
  int degree = 0;

  Polynomial() = default;
  Polynomial(std::initializer_list<double> coefficients);  // lowest power first

  // Horner; inline because root polishing calls it hundreds of times per RPnP solve.
  double operator()(double x) const {
    double v = c[degree];
    for (int k = degree - 1; k >= 0; --k) v = v * x + c[k];
    return v;
  }
  Polynomial Derivative() const;
};

Polynomial operator+(const Polynomial& a, const Polynomial& b);
Polynomial operator-(const Polynomial& a, const Polynomial& b);
Polynomial operator*(const Polynomial& a, const Polynomial& b);  // degrees must sum to <= 8
Polynomial operator*(double s, const Polynomial& a);

// Every real root of p, ascending, each once, to about machine precision. Roots are isolated
// between the real roots of p' (recursively) and polished by bracketed Newton, so no complex
// arithmetic and no eigen-decomposition is needed. Leading coefficients below 1e-14 of the
// largest are dropped; the zero polynomial has no roots by convention.
std::vector<double> RealRoots(const Polynomial& p);
// The same, only those in [lo, hi] (cheaper: intervals outside are never searched).
std::vector<double> RealRoots(const Polynomial& p, double lo, double hi);

}  // namespace imav::pnp
