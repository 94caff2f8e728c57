// Parallel bonds (Potyondy & Cundall 2004): a bonded-particle cantilever against beam theory, and
// breakage at the set tensile and shear strengths.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "tdk/dem/bonds.hpp"

using namespace tdk::dem;
constexpr double kPi = std::numbers::pi;

TEST(Bonds, CantileverDeflectsAsBeamTheoryPredicts) {
  // A straight chain of N+1 touching spheres along x, bonded neighbour to neighbour, particle 0
  // clamped, a small load P in -z on the last. Dynamic relaxation (mass-proportional damping near
  // critical for the first mode) gives the static shape.
  const int nb = 10;
  const double r = 1e-3, rho = 1000.0, e_b = 5e6, g_b = e_b / 2.6, ell = 2 * r, length = nb * ell;
  const BondMaterial mat{.radius_multiplier = 1.0, .youngs_modulus = e_b, .shear_modulus = g_b};
  const double mass = rho * 4.0 / 3.0 * kPi * r * r * r, inertia = 0.4 * mass * r * r;
  const double i_sec = kPi * std::pow(r, 4) / 4.0, a_sec = kPi * r * r;
  const double ei = e_b * i_sec;
  const double p_tip = 3.0 * ei * 1e-3 * length / std::pow(length, 3);  // tip deflection ~ 1e-3 L: linear

  std::vector<BondBody> body(nb + 1);
  for (int k = 0; k <= nb; ++k)
    body[k] = {.x = {k * ell, 0, 0}, .v = {}, .w = {}, .r = r, .m = mass, .inertia = inertia};
  std::vector<Bond> bonds;
  for (int k = 1; k <= nb; ++k) bonds.push_back(make_bond(k, k - 1, body[k], body[k - 1], mat));

  const double mu = mass / ell;
  const double w1 = 1.875104 * 1.875104 * std::sqrt(ei / (mu * std::pow(length, 4)));  // first mode (rad/s)
  const double alpha = 2.0 * w1;
  // The stiffest mode (axial, sqrt(4 Kn / m) ~ 9e4 rad/s) keeps symplectic Euler stable below
  // 2.2e-5 s; 8e-6 s leaves a margin. 32 / w1 of relaxation: the discrete chain's first mode is
  // somewhat below the beam's w1 (the spheres' rotary inertia), and 16 / w1 left 2e-4 unrelaxed.
  const double dt = 8e-6;
  const int steps = static_cast<int>(32.0 / w1 / dt);
  std::vector<Vec3> f(nb + 1), t(nb + 1);
  for (int s = 0; s < steps; ++s) {
    for (int k = 0; k <= nb; ++k) f[k] = t[k] = Vec3{};
    for (auto& b : bonds) {
      const BondForces bf = bond_step(mat, b, body[b.i], body[b.j], dt);
      f[b.i] += bf.f;
      f[b.j] -= bf.f;
      t[b.i] += bf.t_i;
      t[b.j] += bf.t_j;
    }
    f[nb].z -= p_tip;
    for (int k = 1; k <= nb; ++k) {  // particle 0 is clamped
      body[k].v += (dt / mass) * (f[k] - (alpha * mass) * body[k].v);
      body[k].w += (dt / inertia) * (t[k] - (alpha * inertia) * body[k].w);
      body[k].x += dt * body[k].v;
    }
  }
  const double w_tip = -body[nb].x.z;

  // The discrete chain exactly: bond k carries the moment P l (N - k + 1/2) at its midpoint, so the
  // slope jumps by that over Kb = Eb I / l; the shear spring Ks = Gb A / l adds P/Ks per bond.
  double phi_prev = 0.0, w_discrete = 0.0;
  for (int k = 1; k <= nb; ++k) {
    const double phi = phi_prev + p_tip * ell * (nb - k + 0.5) / (ei / ell);
    w_discrete += 0.5 * ell * (phi + phi_prev) + p_tip / (g_b * a_sec / ell);
    phi_prev = phi;
  }
  // Relaxed to well below 1e-4 of the static answer; geometric non-linearity ~ (w/L)^2 = 1e-6.
  EXPECT_NEAR(w_tip / w_discrete, 1.0, 1e-4);
  // Timoshenko (Euler–Bernoulli + shear, kappa = 1): P L^3 / (3 EI) + P L / (G A). The chain
  // integrates the beam's slope by the trapezoidal rule over midpoint moments, which gives exactly
  // (1 - 1/(4 N^2)) of the bending deflection (sum over k of the rule, a closed form).
  const double w_bend = p_tip * std::pow(length, 3) / (3.0 * ei), w_shear = p_tip * length / (g_b * a_sec);
  EXPECT_NEAR(w_tip / (w_bend * (1.0 - 1.0 / (4.0 * nb * nb)) + w_shear), 1.0, 1e-4);
  const double w_beam = w_bend + w_shear;
  EXPECT_NEAR(w_tip / w_beam, 1.0, 1.0 / (4.0 * nb * nb) + 1e-4);
  // And Euler–Bernoulli alone within the shear share (3 E I / (G A L^2) = 0.5 %) plus that.
  const double w_eb = p_tip * std::pow(length, 3) / (3.0 * ei);
  EXPECT_NEAR(w_tip / w_eb, 1.0, 3.0 * ei / (g_b * a_sec * length * length) + 1.0 / (4.0 * nb * nb));
}

namespace {
// Drives body a relative to b at constant velocity `v` until the bond breaks; returns the
// displacement at break (m) and the mode.
std::pair<double, int> drive_to_break(const BondMaterial& mat, const Vec3& v, double dt) {
  const double r = 1e-3;
  BondBody b{.x = {0, 0, 0}, .v = {}, .w = {}, .r = r, .m = 1e-5, .inertia = 4e-12};
  BondBody a{.x = {2 * r, 0, 0}, .v = v, .w = {}, .r = r, .m = 1e-5, .inertia = 4e-12};
  Bond bd = make_bond(1, 0, a, b, mat);
  const Vec3 x0 = a.x;
  for (int s = 0; s < 1000000; ++s) {
    a.x += dt * a.v;
    bond_step(mat, bd, a, b, dt);
    if (bd.broken) return {norm(a.x - x0), bd.broke_by};
  }
  return {0.0, 0};
}
}  // namespace

TEST(Bonds, BreakAtTheSetTensileAndShearStrength) {
  const double e_b = 5e6, g_b = e_b / 2.6, ell = 2e-3, dt = 1e-6;
  const BondMaterial mat{.youngs_modulus = e_b, .shear_modulus = g_b, .tensile_strength = 2e5, .shear_strength = 1e5};
  // Tension: sigma = Eb (d - L)/L reaches sigma_c at an elongation sigma_c L / Eb.
  const double v = 1e-2;  // m/s: 1e-8 m per step, 1.25e-4 of the break elongation
  auto [u_t, mode_t] = drive_to_break(mat, {v, 0, 0}, dt);
  EXPECT_EQ(mode_t, 1);
  EXPECT_NEAR(u_t, mat.tensile_strength * ell / e_b, v * dt * 1.001);
  // Shear: tau = Gb u / L reaches tau_c at u = tau_c L / Gb. The chord turns by u/L (~4 %), which
  // changes the section plane by a second-order amount: (u/L)^2/2 ~ 1e-3 relative.
  auto [u_s, mode_s] = drive_to_break(mat, {0, v, 0}, dt);
  EXPECT_EQ(mode_s, 2);
  EXPECT_NEAR(u_s / (mat.shear_strength * ell / g_b), 1.0, 2e-3);
  // A broken bond gives no force.
  BondBody b{.x = {0, 0, 0}, .v = {}, .w = {}, .r = 1e-3, .m = 1e-5, .inertia = 4e-12};
  BondBody a{.x = {2e-3, 0, 0}, .v = {}, .w = {}, .r = 1e-3, .m = 1e-5, .inertia = 4e-12};
  Bond bd = make_bond(1, 0, a, b, mat);
  bd.broken = true;
  a.x.x += 1e-4;
  EXPECT_EQ(norm(bond_step(mat, bd, a, b, dt).f), 0.0);
}

TEST(Bonds, TouchingPairsFindsNeighboursOnce) {
  std::vector<Vec3> x;
  std::vector<double> r;
  for (int k = 0; k < 5; ++k) {
    x.push_back({k * 2e-3, 0, 0});
    r.push_back(1e-3);
  }
  x.push_back({0, 5e-3, 0});  // far from the chain
  r.push_back(1e-3);
  const auto p = touching_pairs(x, r, 0.01);
  ASSERT_EQ(p.size(), 4u);
  for (std::uint32_t k = 0; k < 4; ++k) EXPECT_EQ(p[k], std::make_pair(k, k + 1));
}
