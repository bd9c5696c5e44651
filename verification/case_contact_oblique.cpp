// Oblique impact of a disk on a wall with Coulomb friction: the 2D analogues of Chung & Ooi
// (2011) tests 6–7, in the gross-sliding and the sticking regimes. Disk of mass m, radius R,
// I = m R^2/2, no initial spin, approaching a tilted half-plane with normal speed v0 and
// tangential speed u0 (along t = perp(N)); linear normal spring (E_r = 1), so J_n = 2 m v0.
//
// Gross sliding (u0 > (1 + e) mu v0 (1 + m R^2/I) = 6 mu v0): the spring sits at the cap
// mu f_n for the whole contact, so J_t = mu J_n exactly and
//   u' = u0 - 2 mu v0,   omega' = mu (R J_n - (1/2) int f_n delta dt) / I
//                                = mu m v0 (2 R - pi v0 / (4 w_n)) / I,
// the second term because the lever to the mid-overlap contact point is R - delta/2
// (int K delta^2 dt = K delta_max^2 pi/(2 w_n)). The rigid-lever value 4 mu v0 / R differs by
// pi delta_max/(8 R) = 0.4 % here, 20x the tolerance: the case checks the lever too.
// Tolerance (w_n dt)^2 at w_n dt = 0.01: second-order leapfrog, no onset error because the
// force is mu f_n from the first contact step.
//
// Sticking: with K^s (1/m + R^2/I) = K^n/m the tangential and normal frequencies are equal, so
// the spring force stays a fixed fraction K^s u0 / (mu K^n v0) = 0.4 of the cap (it never slips)
// and both vanish together after half a period: the contact-point tangential velocity reverses,
// u' - omega' R = -u0, with u' = u0/3 and omega' R = 4 u0/3 (tangential impulse -2 m u0/3).
// Tolerance 2 w dt + 2 delta_max/R at w dt = 0.001, delta_max/R = 1e-4: the incremental spring
// takes a full step's displacement on the first contact step (an O(dt) onset error of at most
// u0 dt in spring displacement, i.e. w u0 dt in rebound velocity), the same again at release
// where the cap reaches zero first; the varying lever R - delta/2 shifts the tangential
// effective mass by at most delta_max/R.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "case.hpp"
#include "contact_two_body.hpp"

namespace vdem::verification {
namespace {

using contact_cases::Body;
using contact_cases::disk_body;

struct Rebound {
  double normal_velocity = 0;      // [L/T] along N, after the impact
  double tangential_velocity = 0;  // [L/T] along T
  double omega = 0;                // [1/T]
  double contact_slip = 0;         // [L/T] v_c . T after, with lever R
};

Rebound oblique(const NoRollingModel::Params& p, double radius, double mass, double v0, double u0,
                double dt) {
  HalfPlane wall;
  wall.normal = {std::cos(2.2), std::sin(2.2)};
  wall.point = {-0.4, 1.3};
  const Vec2 tangent = perp(wall.normal);
  Body b = disk_body(wall.point + (radius + v0 * dt * 4.37) * wall.normal,
                     -v0 * wall.normal + u0 * tangent, radius, mass);
  NoRollingModel::History h;
  bool touched = false;
  Rebound out;
  for (int n = 0; n < 10'000'000; ++n) {
    const GeometryResult g = disk_half_plane(b.disk(), wall);
    if (touched && !g.in_contact()) break;
    touched = touched || g.in_contact();
    const auto e = contact_cases::evaluate_and_commit<NoRollingModel>(p, h, g, dt);
    contact_cases::kick_drift(b, e.loads.i, dt);
  }
  out.normal_velocity = b.v.dot(wall.normal);
  out.tangential_velocity = b.v.dot(tangent);
  out.omega = b.omega;
  out.contact_slip = out.tangential_velocity - b.omega * radius;
  return out;
}

std::vector<Row> gross_sliding() {
  const std::string name = "contact_oblique_wall_gross_sliding";
  const double m = 1.0, r = 1.0, inertia = 0.5 * m * r * r, kn = 1e4, mu = 0.3;
  const double v0 = 1.0, u0 = 3.0, wn = std::sqrt(kn / m), dt = 0.01 / wn;
  NoRollingModel::Params p;
  p.normal = {kn, 1.0};
  p.tangential = {kn, mu};
  const Rebound o = oblique(p, r, m, v0, u0, dt);
  const double tol = 1e-4;
  const std::string why = "leapfrog O(dt^2), w_n dt = 0.01: (w_n dt)^2; at the cap from onset";
  const double omega = mu * m * v0 * (2 * r - std::numbers::pi * v0 / (4 * wn)) / inertia;
  return {
      compare(name, "rebound normal velocity [L/T]", v0, o.normal_velocity, tol, why),
      compare(name, "rebound tangential velocity [L/T]", u0 - 2 * mu * v0, o.tangential_velocity,
              tol, why),
      compare(name, "rebound spin omega [1/T]", omega, o.omega, tol,
              why + "; lever R - delta/2 (rigid lever R would be off by 4e-3)"),
  };
}

std::vector<Row> sticking() {
  const std::string name = "contact_oblique_wall_sticking";
  const double m = 1.0, r = 1.0, inertia = 0.5 * m * r * r, kn = 1e8, mu = 0.5;
  const double ks = kn / m / (1 / m + r * r / inertia);  // equal normal and tangential frequency
  const double v0 = 1.0, u0 = 0.6, wn = std::sqrt(kn / m), dt = 0.001 / wn;
  NoRollingModel::Params p;
  p.normal = {kn, 1.0};
  p.tangential = {ks, mu};
  const Rebound o = oblique(p, r, m, v0, u0, dt);
  const double dmax_over_r = v0 / wn / r;
  const double tol = 2 * 0.001 + 2 * dmax_over_r;
  const std::string why =
      "O(dt) incremental-spring onset and release, 2 w dt = 2e-3, plus lever drift 2 delta/R";
  return {
      compare(name, "rebound normal velocity [L/T]", v0, o.normal_velocity, 1e-6,
              "normal motion is independent of friction: leapfrog (w_n dt)^2 = 1e-6"),
      compare(name, "rebound tangential velocity [L/T]", u0 / 3, o.tangential_velocity, tol, why),
      compare(name, "rebound spin omega R [L/T]", 4 * u0 / 3, o.omega * r, tol, why),
      compare(name, "contact-point slip after / before", -1.0, o.contact_slip / u0, tol, why),
  };
}

Register gross{{"contact_oblique_wall_gross_sliding",
                "Oblique disk–wall impact, gross sliding (2D Chung & Ooi test 6/7, large angle): "
                "tangential impulse mu J_n, spin from the mid-overlap lever",
                [] { return gross_sliding(); }}};
Register stick{{"contact_oblique_wall_sticking",
                "Oblique disk–wall impact, sticking (2D Chung & Ooi test 7, small angle) with "
                "equal normal and tangential frequencies: contact-point velocity reverses",
                [] { return sticking(); }}};

}  // namespace
}  // namespace vdem::verification
