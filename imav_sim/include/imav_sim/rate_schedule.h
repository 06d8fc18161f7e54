// When a sensor fires: the k-th sample (k = 1, 2, ...) at the first physics step at or after
// k / rate. Integer steps, so stamps (step * dt) repeat exactly and never drift.
#pragma once

#include <cmath>
#include <cstdint>

namespace imav::sim {

class RateSchedule {
 public:
  RateSchedule(double rate, double physics_rate) : ratio_(physics_rate / rate) { next_ = StepOf(1); }
  // True (and the schedule moves on) when the sample is due at `step`.
  bool Due(int64_t step) {
    if (step < next_) return false;
    ++k_;
    next_ = StepOf(k_ + 1);
    return true;
  }
  int64_t NextStep() const { return next_; }
  int64_t Count() const { return k_; }

 private:
  int64_t StepOf(int64_t k) const { return static_cast<int64_t>(std::ceil(static_cast<double>(k) * ratio_ - 1e-9)); }
  double ratio_;
  int64_t k_ = 0;
  int64_t next_ = 0;
};

}  // namespace imav::sim
