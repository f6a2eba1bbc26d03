#include "motion/breathing.h"

#include <cmath>
#include <numbers>

namespace vt::motion {

double BreathingOffset(double t_s, double duration_s) {
  const double d = duration_s;
  if (d <= 0 || t_s <= 0 || t_s >= d) return 0.0;
  if (d < 1.0) return d * std::sin(t_s * std::numbers::pi / d);
  return std::sin(t_s * std::numbers::pi / (d / std::floor(d)));
}

}  // namespace vt::motion
