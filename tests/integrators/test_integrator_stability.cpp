// Measured critical time step: the smallest dt at which a precompressed linear-spring network
// gains energy without bound, against vdem::critical_dt (SPEC §5) and against an independent
// eigen-analysis (of the network's stiffness, and of each scheme's amplification matrix).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "contact/critical_dt.hpp"
#include "integrators/gear.hpp"
#include "integrators/leapfrog.hpp"
#include "integrators/studies.hpp"
#include "integrators/symplectic_euler.hpp"
#include "integrators/velocity_verlet.hpp"

namespace {

using vdem::studies::PackedAssembly;
using Matrix = std::vector<std::vector<double>>;

// Largest eigenvalue of a symmetric matrix by cyclic Jacobi rotations (plain loops: small and
// independent of any library eigen-solver).
double symmetric_max_eigenvalue(Matrix a) {
  const std::size_t n = a.size();
  for (int sweep = 0; sweep < 100; ++sweep) {
    double off = 0;
    for (std::size_t p = 0; p < n; ++p)
      for (std::size_t q = p + 1; q < n; ++q) off += a[p][q] * a[p][q];
    if (off < 1e-30) break;
    for (std::size_t p = 0; p < n; ++p)
      for (std::size_t q = p + 1; q < n; ++q) {
        if (a[p][q] == 0) continue;
        const double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        const double t = (theta >= 0 ? 1 : -1) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1 / std::sqrt(t * t + 1), s = t * c;
        for (std::size_t k = 0; k < n; ++k) {  // columns p, q
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (std::size_t k = 0; k < n; ++k) {  // rows p, q
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
      }
  }
  double m = a[0][0];
  for (std::size_t i = 1; i < n; ++i) m = std::max(m, a[i][i]);
  return m;
}

// Spectral radius of a small square matrix by Gelfand's formula, rho = lim |A^N|^(1/N), with
// N = 2^60 reached by repeated normalised squaring.
double spectral_radius(Matrix a) {
  const std::size_t n = a.size();
  double log_scale = 0;  // A^(2^k) = exp(log_scale) * a, |a|_max = 1
  for (int k = 0; k <= 60; ++k) {
    double norm = 0;
    for (auto& row : a)
      for (double x : row) norm = std::max(norm, std::abs(x));
    for (auto& row : a)
      for (double& x : row) x /= norm;
    log_scale += std::log(norm) / std::ldexp(1.0, k);  // accumulated log rho estimate
    if (k == 60) break;
    Matrix b(n, std::vector<double>(n, 0.0));
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t l = 0; l < n; ++l)
        for (std::size_t j = 0; j < n; ++j) b[i][j] += a[i][l] * a[l][j];
    a = b;
  }
  return std::exp(log_scale);
}

constexpr double kK = 1.0, kMass = 1.0, kRadius = 1.0, kDelta0 = 0.01, kPert = 1e-4;

double analytic_pair_dt(double contacts_per_particle) {
  const vdem::PairStiffness k{kK, 1.0, 0.0, 0.0, 0.0};
  const vdem::PairInertia b{1 / kMass, 1 / kMass, 0, 0, kRadius, kRadius};
  return vdem::critical_dt(k, b, contacts_per_particle).min();
}

// Highest angular frequency of the linearised network about equilibrium: K = sum over closed
// contacts of K n n^T - (f/d)(I - n n^T) (the second term: a compressed contact softens the
// transverse direction), restricted to free DOFs, mass-weighted.
double network_max_omega(const PackedAssembly& a) {
  const std::size_t n = a.disks.size();
  std::vector<int> index(n, -1);
  int dof = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (!a.disks[i].fixed) index[i] = 2 * dof++;
  Matrix k(2 * dof, std::vector<double>(2 * dof, 0.0));
  auto add = [&](int r, int c, const double(&b)[2][2], double sign) {
    if (r < 0 || c < 0) return;
    for (int p = 0; p < 2; ++p)
      for (int q = 0; q < 2; ++q) k[r + p][c + q] += sign * b[p][q] / kMass;
  };
  for (auto [i, j] : a.pairs) {
    const vdem::Vec2 d = a.equilibrium[i] - a.equilibrium[j];
    const double dist = d.norm();
    const double overlap = a.disks[i].radius + a.disks[j].radius - dist;
    if (overlap <= 0) continue;
    const double nx = d.x() / dist, ny = d.y() / dist, soft = a.k * overlap / dist;
    const double b[2][2] = {{a.k * nx * nx - soft * (1 - nx * nx), (a.k + soft) * nx * ny},
                            {(a.k + soft) * nx * ny, a.k * ny * ny - soft * (1 - ny * ny)}};
    add(index[i], index[i], b, 1);
    add(index[j], index[j], b, 1);
    add(index[i], index[j], b, -1);
    add(index[j], index[i], b, -1);
  }
  return std::sqrt(symmetric_max_eigenvalue(k));
}

// --- the pair: omega^2 = K/m*, dt_crit = 2/omega exactly for the Verlet family --------------
// Tolerance 0.2 %: the bisection stops at 1e-4 relative; a stable symplectic orbit stays within
// a factor 1/sqrt(1 - (omega dt/2)^2) of its start, below the 1e3 growth threshold for
// dt < (1 - 1e-6) dt_crit, and an unstable one at dt = (1 + eps) dt_crit grows like
// exp(2 sqrt(eps) n), past 1e3 in 4000 steps for eps > 1e-6.
template <class Stepper>
void expect_pair_limit_is_two_over_omega() {
  const PackedAssembly pair = vdem::studies::make_pressed_pair(kK, kMass, kRadius, kDelta0, kPert);
  const double analytic = analytic_pair_dt(1);
  const double measured =
      vdem::studies::measure_critical_dt<Stepper>(pair, 0.5 * analytic, 2 * analytic, 4000, 1e-4);
  EXPECT_NEAR(measured / analytic, 1.0, 2e-3);
}
TEST(CriticalDtPair, Leapfrog) {
  expect_pair_limit_is_two_over_omega<vdem::Leapfrog>();
}
TEST(CriticalDtPair, VelocityVerlet) {
  expect_pair_limit_is_two_over_omega<vdem::VelocityVerlet>();
}
TEST(CriticalDtPair, SymplecticEuler) {
  expect_pair_limit_is_two_over_omega<vdem::SymplecticEuler>();
}

// --- Gear: no strict limit; growth rate from the hand-built amplification matrix --------------
// The matrix is built here by hand in the scaled Nordsieck form r_k = h^k/k! q^(k) for
// q'' = -q (h = omega dt): r_pred = P r (Pascal), residual = -(h^2/2) r0_pred - r2_pred,
// r = r_pred + c residual. Its spectral radius exceeds 1 for every h > 0 for the 5- and 6-value
// Gear (an undamped spring gains energy at any dt, slowly: log rho ~ 2.4e-5 per step at h = 0.3),
// while the 4-value Gear is dissipative (rho < 1). So Gear has no dt below which a persistent
// undamped contact is bounded; what the stepper must show is exactly that growth.
template <int K>
double gear_log_radius(const std::array<double, K>& c, double h) {
  Matrix p(K, std::vector<double>(K, 0.0));
  for (int i = 0; i < K; ++i)
    for (int j = i; j < K; ++j)
      p[i][j] = std::tgamma(j + 1) / (std::tgamma(i + 1) * std::tgamma(j - i + 1));
  Matrix a = p;  // (I + c e^T) P with e^T r = -(h^2/2) r_0 - r_2
  for (int i = 0; i < K; ++i)
    for (int j = 0; j < K; ++j) a[i][j] += c[i] * (-0.5 * h * h * p[0][j] - p[2][j]);
  return std::log(spectral_radius(a));
}

// Growth of (q^2 + v^2) per step of the stepper itself, over steps 20000..40000 (transients of the
// non-dominant roots have died; the peak over the last 200 steps of each window removes the
// oscillation within a period).
template <class Stepper>
double measured_log_growth(double h) {
  vdem::reference::LinearSystem s({1.0}, {0.0}, {1.0}, {1.0}, {0.0});
  Stepper st;
  st.initialize(s, 0);
  const int n1 = 20000, n2 = 40000;
  double e1 = 0, e2 = 0, t = 0;
  for (int i = 0; i < n2; ++i, t += h) {
    st.step(s, t, h);
    const double e = s.q()[0] * s.q()[0] + s.v()[0] * s.v()[0];
    if (i >= n1 - 200 && i < n1) e1 = std::max(e1, e);
    if (i >= n2 - 200) e2 = std::max(e2, e);
  }
  return 0.5 * std::log(e2 / e1) / (n2 - n1);
}

constexpr std::array<double, 5> kGear4{19.0 / 120, 3.0 / 4, 1.0, 1.0 / 2, 1.0 / 12};
constexpr std::array<double, 6> kGear5{3.0 / 20, 251.0 / 360, 1.0, 11.0 / 18, 1.0 / 6, 1.0 / 60};

// Tolerance 1 % of log rho: the windows' peak sampling resolves the amplitude to ~1e-4 relative
// over 2e4 steps of growth e^(0.5 .. 50).
TEST(GearStability, Gear4GrowthMatchesAmplificationMatrix) {
  for (double h : {0.3, 0.5, 0.8}) {
    const double predicted = gear_log_radius<5>(kGear4, h);
    EXPECT_GT(predicted, 0) << "h = " << h;
    EXPECT_NEAR(measured_log_growth<vdem::Gear4>(h) / predicted, 1.0, 0.01) << "h = " << h;
  }
}
TEST(GearStability, Gear5GrowthMatchesAmplificationMatrix) {
  for (double h : {0.3, 0.5, 0.8}) {
    const double predicted = gear_log_radius<6>(kGear5, h);
    EXPECT_GT(predicted, 0) << "h = " << h;
    EXPECT_NEAR(measured_log_growth<vdem::Gear5>(h) / predicted, 1.0, 0.01) << "h = " << h;
  }
}
// The 4-value Gear, by contrast, is dissipative below h = 1: energy decays.
TEST(GearStability, FourValueGearDissipates) {
  constexpr std::array<double, 4> c{1.0 / 6, 5.0 / 6, 1.0, 1.0 / 3};
  for (double h : {0.3, 0.8}) {
    EXPECT_LT(gear_log_radius<4>(c, h), 0) << "h = " << h;
    EXPECT_LT(measured_log_growth<vdem::GearPC<4>>(h), 0) << "h = " << h;
  }
}

// --- packed assemblies ----------------------------------------------------------------------
// A chain of 10 free disks between two fixed ones: 2 contacts per disk, so SPEC's estimate is
// 2/sqrt(2 K/m*) = sqrt(m/K); the chain's top mode is 2 sqrt(K/m) sin(10 pi/22), so the true
// limit is 1.0103 times the estimate. Expect within 5 % of the estimate and, tighter (0.2 %),
// the network eigen-analysis.
TEST(CriticalDtAssembly, ChainLeapfrog) {
  const PackedAssembly chain =
      vdem::studies::make_packed_lattice(12, 1, kK, kMass, kRadius, kDelta0, kPert);
  const double estimate = analytic_pair_dt(2);
  const double measured = vdem::studies::measure_critical_dt<vdem::Leapfrog>(
      chain, 0.5 * estimate, 2 * estimate, 4000, 1e-4);
  EXPECT_NEAR(measured / estimate, 1.0, 0.05);
  EXPECT_GE(measured, estimate * (1 - 2e-3));  // the estimate is safe
  EXPECT_NEAR(measured * network_max_omega(chain) / 2, 1.0, 2e-3);
}

// A triangular packing (8 x 8, outer ring fixed, 6 contacts per interior disk) in 2D. SPEC's
// dense-packing estimate (stiffness x 6) is conservative here by ~sqrt(2) (the lattice's top
// mode is ~6 K/m, not 12 K/m): expect measured >= estimate, and 0.2 % agreement with the
// network eigen-analysis.
TEST(CriticalDtAssembly, TriangularPackingVelocityVerlet) {
  const PackedAssembly hex =
      vdem::studies::make_packed_lattice(8, 8, kK, kMass, kRadius, kDelta0, kPert);
  const double estimate = analytic_pair_dt(6);
  const double measured = vdem::studies::measure_critical_dt<vdem::VelocityVerlet>(
      hex, 0.5 * estimate, 3 * estimate, 4000, 1e-4);
  EXPECT_GE(measured, estimate);
  EXPECT_LE(measured, 1.6 * estimate);
  EXPECT_NEAR(measured * network_max_omega(hex) / 2, 1.0, 2e-3);
}

}  // namespace
