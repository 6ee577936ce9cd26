#pragma once
// The smoothsteps (ramps from 0 to 1 over [0, 1], flat before and after), with their
// derivatives: the cubic one (C¹: zero slope at both ends; the platforms' start-up ramp) and the
// quintic one (C²: zero slope and curvature at both ends; the motion layer's ramps). Header only,
// allocation-free, no exceptions.

namespace mocca {

/// Value and first two derivatives of a scalar function (of u, or of time: see each function).
struct Scalar3 {
  double x = 0.0;    ///< value
  double dx = 0.0;   ///< first derivative (d/du, or d/dt [1/s])
  double ddx = 0.0;  ///< second derivative (d²/du², or d²/dt² [1/s²])
};

/// The cubic smoothstep s(u) = 3u² − 2u³ on [0, 1] (0 below, 1 above) with ds/du = 6u(1 − u)
/// and d²s/du² = 6 − 12u inside (the derivatives are those of the polynomial: callers use them
/// for u in [0, 1)).
inline Scalar3 cubicSmoothstep(double u) {
  Scalar3 r;
  if (u <= 0.0) {
    r.x = 0.0;
  } else if (u >= 1.0) {
    r.x = 1.0;
  } else {
    r.x = u * u * (3.0 - 2.0 * u);
  }
  r.dx = 6.0 * u * (1.0 - u);
  r.ddx = 6.0 - 12.0 * u;
  return r;
}

/// The quintic smoothstep S(u) = 10u³ − 15u⁴ + 6u⁵ of u = (t − t_a)/(t_b − t_a), clamped to [0, 1]
/// outside [t_a, t_b], with its time derivatives. S', S'' vanish at both ends, so the ramp is C².
/// t_b ≤ t_a gives a step at t_a (value 0 before, 1 from t_a on).
inline Scalar3 smoothRamp(double t, double t_a, double t_b) {
  Scalar3 r;
  if (!(t_b > t_a)) {
    r.x = t >= t_a ? 1.0 : 0.0;
    return r;
  }
  if (t <= t_a) return r;
  if (t >= t_b) {
    r.x = 1.0;
    return r;
  }
  const double T = t_b - t_a;
  const double u = (t - t_a) / T;
  const double u2 = u * u;
  r.x = u2 * u * (10.0 + u * (-15.0 + 6.0 * u));
  r.dx = 30.0 * u2 * (1.0 - u) * (1.0 - u) / T;
  r.ddx = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (T * T);
  return r;
}

}  // namespace mocca
