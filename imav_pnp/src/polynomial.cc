#include "imav_pnp/polynomial.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace imav::pnp {

Polynomial::Polynomial(std::initializer_list<double> coefficients) {
  if (coefficients.size() == 0 || coefficients.size() > c.size()) {
    throw std::invalid_argument("Polynomial: 1 to 9 coefficients");
  }
  std::copy(coefficients.begin(), coefficients.end(), c.begin());
  degree = static_cast<int>(coefficients.size()) - 1;
}

double Polynomial::operator()(double x) const {
  double v = c[degree];
  for (int k = degree - 1; k >= 0; --k) v = v * x + c[k];
  return v;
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

// The root of p in [a, b], where p(a) and p(b) differ in sign and p is monotonic: Newton while it
// stays inside the shrinking bracket, the Illinois variant of regula falsi when it does not.
double Bracketed(const Polynomial& p, const Polynomial& dp, double a, double b) {
  double fa = p(a), fb = p(b);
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

void RootsIn(const Polynomial& p, double lo, double hi, std::vector<double>* roots) {
  if (p.degree == 0) return;
  if (p.degree == 1) {
    const double r = -p.c[0] / p.c[1];
    if (r >= lo && r <= hi) roots->push_back(r);
    return;
  }
  const Polynomial dp = p.Derivative();
  std::vector<double> critical;
  RootsIn(Trimmed(dp), lo, hi, &critical);
  std::vector<double> knots;
  knots.push_back(lo);
  knots.insert(knots.end(), critical.begin(), critical.end());
  knots.push_back(hi);
  double scale = 0.0;
  for (int k = 0; k <= p.degree; ++k) scale = std::max(scale, std::abs(p.c[k]));
  for (size_t i = 0; i + 1 < knots.size(); ++i) {
    const double a = knots[i], b = knots[i + 1];
    const double fa = p(a), fb = p(b);
    if (fa == 0.0) {
      roots->push_back(a);
    } else if ((fa < 0.0) != (fb < 0.0) && fb != 0.0) {
      roots->push_back(Bracketed(p, dp, a, b));
    }
  }
  if (p(hi) == 0.0) roots->push_back(hi);
  // A double root touches zero at a critical point without a sign change.
  for (double x : critical) {
    if (std::abs(p(x)) <= 1e-13 * scale * std::max(1.0, std::pow(std::abs(x), p.degree))) roots->push_back(x);
  }
  std::sort(roots->begin(), roots->end());
  roots->erase(std::unique(roots->begin(), roots->end(),
                           [](double x, double y) { return std::abs(x - y) <= 1e-12 * std::max(1.0, std::abs(x)); }),
               roots->end());
}

}  // namespace

std::vector<double> RealRoots(const Polynomial& p) {
  const Polynomial q = Trimmed(p);
  std::vector<double> roots;
  if (q.degree == 0) return roots;
  // Fujiwara's bound: every root has |x| <= 2 max_k |c_{n-k} / c_n|^(1/k) (tighter than Cauchy's,
  // so fewer bisections in the outer intervals).
  double bound = 0.0;
  for (int k = 1; k <= q.degree; ++k) {
    const double ratio = std::abs(q.c[q.degree - k] / q.c[q.degree]);
    bound = std::max(bound, std::pow(k == q.degree ? 0.5 * ratio : ratio, 1.0 / k));
  }
  bound = 2.0 * bound * (1.0 + 1e-12) + 1e-300;
  RootsIn(q, -bound, bound, &roots);
  return roots;
}

}  // namespace imav::pnp
