#include "imav_pnp/polynomial.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace imav::pnp {

Polynomial::Polynomial(std::initializer_list<double> coefficients) {
  if (coefficients.size() == 0 || coefficients.size() > c.size()) {
    throw std::invalid_argument("Polynomial: 1 to 9 coefficients");
  }
  std::copy(coefficients.begin(), coefficients.end(), c.begin());
  degree = static_cast<int>(coefficients.size()) - 1;
}

Polynomial Polynomial::Derivative() const {
  Polynomial d;
  d.degree = std::max(0, degree - 1);
  for (int k = 1; k <= degree; ++k) d.c[k - 1] = k * c[k];
  return d;
}

Polynomial operator+(const Polynomial& a, const Polynomial& b) {
  Polynomial s;
  s.degree = std::max(a.degree, b.degree);
  for (int k = 0; k <= s.degree; ++k) s.c[k] = a.c[k] + b.c[k];
  return s;
}

Polynomial operator-(const Polynomial& a, const Polynomial& b) { return a + (-1.0) * b; }

Polynomial operator*(const Polynomial& a, const Polynomial& b) {
  if (a.degree + b.degree > Polynomial::kMaxDegree) throw std::invalid_argument("Polynomial: degree above 8");
  Polynomial p;
  p.degree = a.degree + b.degree;
  for (int i = 0; i <= a.degree; ++i) {
    for (int j = 0; j <= b.degree; ++j) p.c[i + j] += a.c[i] * b.c[j];
  }
  return p;
}

Polynomial operator*(double s, const Polynomial& a) {
  Polynomial p = a;
  for (int k = 0; k <= p.degree; ++k) p.c[k] *= s;
  return p;
}

namespace {

Polynomial Trimmed(const Polynomial& p) {
  double largest = 0.0;
  for (int k = 0; k <= p.degree; ++k) largest = std::max(largest, std::abs(p.c[k]));
  Polynomial q = p;
  while (q.degree > 0 && std::abs(q.c[q.degree]) <= 1e-14 * largest) --q.degree;
  return q;
}

// Roots found so far, ascending; fixed capacity (a degree-8 polynomial has at most 8).
struct RootList {
  std::array<double, Polynomial::kMaxDegree> x;
  int n = 0;
  void Add(double r) {
    if (n > 0 && std::abs(r - x[n - 1]) <= 1e-12 * std::max(1.0, std::abs(r))) return;  // found twice
    if (n < static_cast<int>(x.size())) x[n++] = r;
  }
};

// The root of p in [a, b], where fa = p(a) and fb = p(b) differ in sign and p is monotonic:
// Newton while it stays inside the shrinking bracket, the Illinois variant of regula falsi when it
// does not.
double Bracketed(const Polynomial& p, const Polynomial& dp, double a, double b, double fa, double fb) {
  int last_side = 0;
  double x = a - fa * (b - a) / (fb - fa);
  if (!(x > a && x < b)) x = 0.5 * (a + b);
  for (int it = 0; it < 100; ++it) {
    const double fx = p(x);
    if (fx == 0.0) return x;
    if ((fx < 0.0) == (fa < 0.0)) {
      a = x;
      fa = fx;
      if (last_side == -1) fb *= 0.5;  // Illinois: keep the stale end from stalling the secant
      last_side = -1;
    } else {
      b = x;
      fb = fx;
      if (last_side == 1) fa *= 0.5;
      last_side = 1;
    }
    const double d = dp(x);
    double next = d != 0.0 ? x - fx / d : a;
    const bool newton = next > a && next < b;
    if (!newton) next = a - fa * (b - a) / (fb - fa);
    if (!(next > a && next < b)) next = 0.5 * (a + b);
    // Newton converges quadratically: once its step is this small the next one is below rounding,
    // where the polynomial's own rounding noise would only make it wander.
    const double scale = std::max(1.0, std::abs(x));
    if ((newton && std::abs(next - x) <= 1e-12 * scale) || b - a <= 4e-16 * scale) return next;
    x = next;
  }
  return x;
}

// The real roots of p in [lo, hi], ascending: p is monotonic between consecutive roots of p'.
RootList RootsIn(const Polynomial& p, double lo, double hi) {
  RootList roots;
  if (p.degree == 0) return roots;
  if (p.degree == 1) {
    const double r = -p.c[0] / p.c[1];
    if (r >= lo && r <= hi) roots.Add(r);
    return roots;
  }
  const Polynomial dp = p.Derivative();
  const RootList critical = RootsIn(Trimmed(dp), lo, hi);
  double scale = 0.0;
  for (int k = 0; k <= p.degree; ++k) scale = std::max(scale, std::abs(p.c[k]));
  double a = lo, fa = p(lo);
  for (int i = 0; i <= critical.n; ++i) {
    const double b = i < critical.n ? critical.x[i] : hi;
    const double fb = p(b);
    if (fa == 0.0) {
      roots.Add(a);
    } else if (fb != 0.0 && (fa < 0.0) != (fb < 0.0)) {
      roots.Add(Bracketed(p, dp, a, b, fa, fb));
    } else if (i < critical.n &&
               std::abs(fb) <= 1e-13 * scale * std::max(1.0, std::pow(std::abs(b), p.degree))) {
      roots.Add(b);  // a double root touches zero at a critical point without a sign change
    }
    a = b;
    fa = fb;
  }
  if (fa == 0.0) roots.Add(hi);
  return roots;
}

}  // namespace

std::vector<double> RealRoots(const Polynomial& p) {
  return RealRoots(p, -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
}

std::vector<double> RealRoots(const Polynomial& p, double lo, double hi) {
  const Polynomial q = Trimmed(p);
  if (q.degree == 0) return {};
  // Fujiwara's bound: every root has |x| <= 2 max_k |c_{n-k} / c_n|^(1/k) (tighter than Cauchy's,
  // so fewer bisections in the outer intervals).
  double bound = 0.0;
  for (int k = 1; k <= q.degree; ++k) {
    const double ratio = std::abs(q.c[q.degree - k] / q.c[q.degree]);
    bound = std::max(bound, std::pow(k == q.degree ? 0.5 * ratio : ratio, 1.0 / k));
  }
  bound = 2.0 * bound * (1.0 + 1e-12) + 1e-300;
  lo = std::max(lo, -bound);
  hi = std::min(hi, bound);
  if (!(lo <= hi)) return {};
  const RootList roots = RootsIn(q, lo, hi);
  return std::vector<double>(roots.x.begin(), roots.x.begin() + roots.n);
}

}  // namespace imav::pnp
