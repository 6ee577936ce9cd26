#pragma once
// Private: the exact integral of the momentum dynamics (Eq. 1) over one segment on which every
// contact wrench is linear in time. Quantities are per unit mass: v = l / m, k = kappa / m, and
// the aggregated contact terms of the segment's two end knots (0 at the start, 1 at the end):
//   F = sum_c R_WC f_c / m              net contact force [m/s^2]
//   T = sum_c R_WC tau_c / m            net contact torque at the contact origins [m^2/s^2]
//   M = sum_c p_WC x (R_WC f_c) / m     moment of the forces about the world origin [m^2/s^2]
// On s in [0, h]: F(s) = F0 + (F1 - F0) s / h (likewise T, M), and
//   r(s) = r0 + v0 s + (g + F0) s^2 / 2 + (F1 - F0) s^3 / (6 h)
//   v(s) = v0 + (g + F0) s + (F1 - F0) s^2 / (2 h)
//   k(s) = k0 + int_0^s (T + M) - I(s),  I(s) = int_0^s r(q) x F(q) dq  (a degree-5 polynomial).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace mocca::centroidal::detail {

using Vec3 = Eigen::Vector3d;

struct UnitState {
  Vec3 r = Vec3::Zero();  // [m]
  Vec3 v = Vec3::Zero();  // [m/s]
  Vec3 k = Vec3::Zero();  // [m^2/s]
};

struct KnotTerms {
  Vec3 F = Vec3::Zero();
  Vec3 T = Vec3::Zero();
  Vec3 M = Vec3::Zero();
};

/// Polynomial coefficients a_i of r(s) and b_j of F(s).
struct SegmentPoly {
  Vec3 a[4];
  Vec3 b[2];
};

inline SegmentPoly segmentPoly(const Vec3& r0, const Vec3& v0, const Vec3& F0, const Vec3& F1,
                               const Vec3& g, double h) {
  SegmentPoly p;
  p.a[0] = r0;
  p.a[1] = v0;
  p.a[2] = 0.5 * (g + F0);
  p.a[3] = (F1 - F0) / (6.0 * h);
  p.b[0] = F0;
  p.b[1] = (F1 - F0) / h;
  return p;
}

/// I(s) = int_0^s r x F.
/// c_e = s^e / e for e = 1..5 (index e).
inline void powerWeights(double s, double c[6]) {
  double pe = 1.0;
  c[0] = 0.0;
  for (int e = 1; e <= 5; ++e) {
    pe *= s;
    c[e] = pe / e;
  }
}

inline Vec3 crossIntegral(const SegmentPoly& p, double s) {
  double w[6];
  powerWeights(s, w);
  Vec3 I = Vec3::Zero();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 2; ++j) {
      const int e = i + j + 1;
      I += p.a[i].cross(p.b[j]) * w[e];
    }
  }
  return I;
}

/// State at s in [0, h] from the state at the segment start.
inline UnitState integrateSegment(const UnitState& x0, const KnotTerms& u0, const KnotTerms& u1,
                                  const Vec3& g, double h, double s) {
  const SegmentPoly p = segmentPoly(x0.r, x0.v, u0.F, u1.F, g, h);
  UnitState x;
  x.r = p.a[0] + s * (p.a[1] + s * (p.a[2] + s * p.a[3]));
  x.v = p.a[1] + s * (2.0 * p.a[2] + s * 3.0 * p.a[3]);
  const Vec3 TM0 = u0.T + u0.M;
  const Vec3 TM1 = u1.T + u1.M;
  x.k = x0.k + TM0 * s + (TM1 - TM0) * (s * s / (2.0 * h)) - crossIntegral(p, s);
  return x;
}

/// Linear maps da_i / dxi and db_j / dxi for xi = (r0, v0, F0, F1) (3 x 12 each).
inline void polyMaps(double h, Eigen::Matrix<double, 3, 12> A[4],
                     Eigen::Matrix<double, 3, 12> B[2]) {
  const Eigen::Matrix3d I3 = Eigen::Matrix3d::Identity();
  for (int i = 0; i < 4; ++i) A[i].setZero();
  for (int j = 0; j < 2; ++j) B[j].setZero();
  A[0].block<3, 3>(0, 0) = I3;
  A[1].block<3, 3>(0, 3) = I3;
  A[2].block<3, 3>(0, 6) = 0.5 * I3;
  A[3].block<3, 3>(0, 6) = -I3 / (6.0 * h);
  A[3].block<3, 3>(0, 9) = I3 / (6.0 * h);
  B[0].block<3, 3>(0, 6) = I3;
  B[1].block<3, 3>(0, 6) = -I3 / h;
  B[1].block<3, 3>(0, 9) = I3 / h;
}

inline Eigen::Matrix3d skew(const Vec3& a) {
  Eigen::Matrix3d S;
  S << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return S;
}

/// dI(h)/dxi (3 x 12).
inline Eigen::Matrix<double, 3, 12> crossIntegralJacobian(const SegmentPoly& p, double h) {
  Eigen::Matrix<double, 3, 12> A[4], B[2];
  polyMaps(h, A, B);
  double w[6];
  powerWeights(h, w);
  Eigen::Matrix<double, 3, 12> J = Eigen::Matrix<double, 3, 12>::Zero();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 2; ++j) {
      const int e = i + j + 1;
      const double c = w[e];
      // d(a x b) = -[b]x da + [a]x db
      J += c * (-skew(p.b[j]) * A[i] + skew(p.a[i]) * B[j]);
    }
  }
  return J;
}

/// Hessian of y . I(h) with respect to xi (12 x 12, symmetric, independent of xi).
inline Eigen::Matrix<double, 12, 12> crossIntegralHessian(const Vec3& y, double h) {
  Eigen::Matrix<double, 3, 12> A[4], B[2];
  polyMaps(h, A, B);
  // y . (a x b) = a^T S b with S = -[y]x.
  const Eigen::Matrix3d S = -skew(y);
  double w[6];
  powerWeights(h, w);
  Eigen::Matrix<double, 12, 12> H = Eigen::Matrix<double, 12, 12>::Zero();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 2; ++j) {
      const int e = i + j + 1;
      const double c = w[e];
      const Eigen::Matrix<double, 12, 12> X = A[i].transpose() * S * B[j];
      H += c * (X + X.transpose());
    }
  }
  return H;
}

}  // namespace mocca::centroidal::detail
