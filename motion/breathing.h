// The breathing oscillation added to the spine during hold and wait phases (paper §4).
#pragma once

namespace vt::motion {

// c (§4): "We obtained good behavior with c = 0.007" (radians).
inline constexpr double kBreathingAmplitudeRad = 0.007;

// f(t) of §4 for an oscillation lasting `duration_s` = d > 0, at t in [0, d]:
// d·sin(tπ/d) when d < 1, else sin(tπ/(d/⌊d⌋)). Both are zero at t = 0 and t = d, so the phase
// after the oscillation needs no blend. 0 outside [0, d] and for d <= 0.
double BreathingOffset(double t_s, double duration_s);

}  // namespace vt::motion
