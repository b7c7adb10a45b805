#include "runtime/random.hpp"

#include <cmath>

namespace slp {

double Random::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Marsaglia polar: a point uniform in the unit disc (by rejection, accepted with probability
  // π/4) gives two independent standard normals.
  double u = 0.0, v = 0.0, s = 0.0;
  do {
    u = 2.0 * uniform() - 1.0;
    v = 2.0 * uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double factor = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * factor;
  has_spare_ = true;
  return u * factor;
}

double Random::normal(double mean, double variance) {
  if (variance == 0.0) return mean;
  return mean + std::sqrt(variance) * normal();
}

}  // namespace slp
