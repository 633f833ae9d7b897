#include "model/dart_model.hpp"

#include <cmath>
#include <numbers>

namespace dartcatch::model {
namespace {

/// cos ϑ with its magnitude floored at kMinCosPitch (sign kept); `clamped` tells whether the
/// floor was active, in which case its derivative with respect to ϑ is zero.
double guarded_cos(double theta, bool* clamped) {
  const double c = std::cos(theta);
  if (std::abs(c) >= kMinCosPitch) {
    *clamped = false;
    return c;
  }
  *clamped = true;
  return c < 0.0 ? -kMinCosPitch : kMinCosPitch;
}

double wrap_angle(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

using Row = Eigen::Matrix<double, 1, kDartStateDim>;

/// Aerodynamic terms of Eq. 6.21: A_i = C_f v² sin α_i + C_d v ω_i (Eq. 6.13, 6.15, 6.20),
/// with their gradients ∂A_i/∂z when `dA1`/`dA2` are non-null.
struct Aero {
  double A1, A2;
};

Aero aero_terms(const DartParams& p, const DartState& z, Row* dA1, Row* dA2) {
  const double vx = z[kVelX], vy = z[kVelY], vz = z[kVelZ];
  const double v2 = vx * vx + vy * vy + vz * vz;
  const double v = std::sqrt(v2);
  // Eq. 6.14 (ERRATA): α_x = ϑ − atan2(ẏ, −ż), α_y = ψ − atan2(−ẋ, −ż).
  const double ax = z[kPitch] - std::atan2(vy, -vz);
  const double ay = z[kYaw] - std::atan2(-vx, -vz);
  const double sax = std::sin(ax), say = std::sin(ay);
  Aero a{};
  a.A1 = p.C_f * v2 * sax + p.C_d * v * z[kOmega1];
  a.A2 = p.C_f * v2 * say + p.C_d * v * z[kOmega2];
  if (dA1 == nullptr || dA2 == nullptr) return a;

  // ∂α_x/∂(ẏ, ż) = (ż, −ẏ)/(ẏ² + ż²); ∂α_y/∂(ẋ, ż) = (−ż, ẋ)/(ẋ² + ż²).
  const double nyz = vy * vy + vz * vz, nxz = vx * vx + vz * vz;
  const double kMin2 = kMinSpeed * kMinSpeed;
  const double dax_dvy = nyz > kMin2 ? vz / nyz : 0.0;
  const double dax_dvz = nyz > kMin2 ? -vy / nyz : 0.0;
  const double day_dvx = nxz > kMin2 ? -vz / nxz : 0.0;
  const double day_dvz = nxz > kMin2 ? vx / nxz : 0.0;
  // ∂v/∂ṙ = ṙ / v
  const double inv_v = v > kMinSpeed ? 1.0 / v : 0.0;
  const double cax = std::cos(ax), cay = std::cos(ay);

  dA1->setZero();
  dA2->setZero();
  for (int i = 0; i < 3; ++i) {
    const double vi = z[kVelX + i];
    (*dA1)[kVelX + i] = p.C_f * 2.0 * vi * sax + p.C_d * z[kOmega1] * vi * inv_v;
    (*dA2)[kVelX + i] = p.C_f * 2.0 * vi * say + p.C_d * z[kOmega2] * vi * inv_v;
  }
  (*dA1)[kVelY] += p.C_f * v2 * cax * dax_dvy;
  (*dA1)[kVelZ] += p.C_f * v2 * cax * dax_dvz;
  (*dA1)[kPitch] = p.C_f * v2 * cax;
  (*dA1)[kOmega1] = p.C_d * v;
  (*dA2)[kVelX] += p.C_f * v2 * cay * day_dvx;
  (*dA2)[kVelZ] += p.C_f * v2 * cay * day_dvz;
  (*dA2)[kYaw] = p.C_f * v2 * cay;
  (*dA2)[kOmega2] = p.C_d * v;
  return a;
}

}  // namespace

DartParams parse_dart_params(const ConfigNode& node) {
  DartParams p{};
  const ConfigNode g = node.child("geometry");
  p.l_T = g.number("tip_length", 0.0, 0.3, "m");
  p.l_S = g.number("marker_mb_distance", 1e-3, 0.3, "m");
  p.l_B = g.number("marker_fm_distance", 1e-3, 0.3, "m");
  p.l_D = g.number("marker_f_offset", -0.3, 0.3, "m");
  g.reject_unknown_keys();
  const ConfigNode a = node.child("aerodynamics");
  p.C_f = a.number("lift", 0.0, 10.0, "1/m");
  p.C_d = a.number("damping", 0.0, 1.0, "m");
  p.C_l = a.number("lever", 0.0, 10000.0, "1/m");
  a.reject_unknown_keys();
  p.gravity = node.number("gravity", 0.0, 20.0, "m/s²");
  const ConfigNode b = node.child("body");
  p.body.length = b.number("length", 0.01, 0.5, "m");
  p.body.barrel_radius = 0.5 * b.number("barrel_diameter", 0.0, 0.05, "m");
  p.body.flight_radius = 0.5 * b.number("flight_span", 0.0, 0.1, "m");
  p.body.flight_length = b.number("flight_length", 0.0, p.body.length, "m");
  p.body.mass = b.number("mass", 0.0, 0.2, "kg");
  b.reject_unknown_keys();
  node.reject_unknown_keys();
  return p;
}

DartModel::DartModel(const DartParams& params) : p_(params) {}

Matrix3 DartModel::rotation(const DartState& z) {
  const double st = std::sin(z[kPitch]), ct = std::cos(z[kPitch]);
  const double sp = std::sin(z[kYaw]), cp = std::cos(z[kYaw]);
  Matrix3 R;                  // Eq. 6.3
  R << cp, sp * st, sp * ct,  //
      0.0, ct, -st,           //
      -sp, cp * st, cp * ct;
  return R;
}

Vec3 DartModel::axis(const DartState& z) {
  const double st = std::sin(z[kPitch]), ct = std::cos(z[kPitch]);
  const double sp = std::sin(z[kYaw]), cp = std::cos(z[kYaw]);
  return Vec3(sp * ct, -st, cp * ct);
}

Vec2 DartModel::angles_of_attack(const DartState& z) {
  return Vec2(wrap_angle(z[kPitch] - std::atan2(z[kVelY], -z[kVelZ])),
              wrap_angle(z[kYaw] - std::atan2(-z[kVelX], -z[kVelZ])));
}

bool DartModel::pitch_singular(const DartState& z) {
  return std::abs(std::cos(z[kPitch])) < kMinCosPitch;
}

Vec3 DartModel::tip(const DartState& z) const {
  return z.head<3>() - p_.l_T * axis(z);  // Eq. 6.40
}

DartState DartModel::derivative(const DartState& z, FlightStage u) const {
  bool clamped = false;
  const double ct = guarded_cos(z[kPitch], &clamped);
  DartState f;
  f.head<3>() = z.segment<3>(kVelX);
  f[kPitch] = z[kOmega1];             // Eq. 6.7: ϑ̇ = ω₁
  f[kYaw] = z[kOmega2] / ct;          // ψ̇ = ω₂ / cos ϑ
  if (u == FlightStage::kHandHeld) {  // Eq. 6.11 (ERRATA: ten entries)
    f.segment<3>(kVelX).setZero();
    f[kOmega1] = 0.0;
    f[kOmega2] = 0.0;
    return f;
  }
  // Eq. 6.21 (ERRATA reading).
  const Aero a = aero_terms(p_, z, nullptr, nullptr);
  const double st = std::sin(z[kPitch]);
  const double sp = std::sin(z[kYaw]), cp = std::cos(z[kYaw]);
  const double ct_true = std::cos(z[kPitch]);
  f[kVelX] = sp * st * a.A1 - cp * a.A2;
  f[kVelY] = -p_.gravity + ct_true * a.A1;
  f[kVelZ] = cp * st * a.A1 + sp * a.A2;
  f[kOmega1] = -p_.C_l * a.A1;
  f[kOmega2] = -p_.C_l * a.A2;
  return f;
}

DartJacobian DartModel::derivative_jacobian(const DartState& z, FlightStage u) const {
  DartJacobian J = DartJacobian::Zero();
  bool clamped = false;
  const double ct = guarded_cos(z[kPitch], &clamped);
  const double st = std::sin(z[kPitch]);
  J(kPosX, kVelX) = J(kPosY, kVelY) = J(kPosZ, kVelZ) = 1.0;
  J(kPitch, kOmega1) = 1.0;
  J(kYaw, kOmega2) = 1.0 / ct;
  // ∂(ω₂/cos ϑ)/∂ϑ = ω₂ sin ϑ / cos² ϑ; zero where cos ϑ is clamped.
  if (!clamped) J(kYaw, kPitch) = z[kOmega2] * st / (ct * ct);
  if (u == FlightStage::kHandHeld) return J;

  Row dA1, dA2;
  const Aero a = aero_terms(p_, z, &dA1, &dA2);
  const double ctt = std::cos(z[kPitch]);
  const double sp = std::sin(z[kYaw]), cp = std::cos(z[kYaw]);
  // ẍ = sψ sϑ A₁ − cψ A₂
  J.row(kVelX) = sp * st * dA1 - cp * dA2;
  J(kVelX, kPitch) += sp * ctt * a.A1;
  J(kVelX, kYaw) += cp * st * a.A1 + sp * a.A2;
  // ÿ = −g + cϑ A₁
  J.row(kVelY) = ctt * dA1;
  J(kVelY, kPitch) += -st * a.A1;
  // z̈ = cψ sϑ A₁ + sψ A₂
  J.row(kVelZ) = cp * st * dA1 + sp * dA2;
  J(kVelZ, kPitch) += cp * ctt * a.A1;
  J(kVelZ, kYaw) += -sp * st * a.A1 + cp * a.A2;
  // ω̇ᵢ = −C_l Aᵢ
  J.row(kOmega1) = -p_.C_l * dA1;
  J.row(kOmega2) = -p_.C_l * dA2;
  return J;
}

MarkerVector DartModel::markers(const DartState& z) const {
  const Vec3 r = z.head<3>();
  const Vec3 e = axis(z);
  MarkerVector y;  // Eq. 6.10
  y.segment<3>(0) = r - p_.l_D * e;
  y.segment<3>(3) = r + (p_.l_B - p_.l_D) * e;
  y.segment<3>(6) = r + (p_.l_B - p_.l_D + p_.l_S) * e;
  return y;
}

OutputJacobian DartModel::markers_jacobian(const DartState& z) const {
  const double st = std::sin(z[kPitch]), ct = std::cos(z[kPitch]);
  const double sp = std::sin(z[kYaw]), cp = std::cos(z[kYaw]);
  const Vec3 de_dtheta(-sp * st, -ct, -cp * st);
  const Vec3 de_dpsi(cp * ct, 0.0, -sp * ct);
  const double k[3] = {-p_.l_D, p_.l_B - p_.l_D, p_.l_B - p_.l_D + p_.l_S};
  OutputJacobian C = OutputJacobian::Zero();
  for (int m = 0; m < 3; ++m) {
    C.block<3, 3>(3 * m, kPosX).setIdentity();
    C.block<3, 1>(3 * m, kPitch) = k[m] * de_dtheta;
    C.block<3, 1>(3 * m, kYaw) = k[m] * de_dpsi;
  }
  return C;
}

}  // namespace dartcatch::model
