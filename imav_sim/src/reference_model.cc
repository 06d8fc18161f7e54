#include "imav_sim/reference_model.h"

namespace imav::sim {

void SecondOrder::Step(double u, double dt) {
  // Error e = y - u obeys e'' + 2 zeta wn e' + wn^2 e = 0: advance it in closed form.
  const double e = y_ - u, de = dy_;
  const double a = zeta_ * wn_;
  const double decay = std::exp(-a * dt);
  if (zeta_ < 1.0) {
    const double wd = wn_ * std::sqrt(1.0 - zeta_ * zeta_);
    const double c = std::cos(wd * dt), s = std::sin(wd * dt);
    const double b = (de + a * e) / wd;  // e(t) = exp(-a t) (e0 cos + b sin)
    y_ = u + decay * (e * c + b * s);
    dy_ = decay * ((-a * e + wd * b) * c + (-a * b - wd * e) * s);
  } else {
    const double b = de + a * e;  // e(t) = exp(-a t) (e0 + b t)
    y_ = u + decay * (e + b * dt);
    dy_ = decay * (b - a * (e + b * dt));
  }
}

}  // namespace imav::sim
