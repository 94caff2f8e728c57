// Contact stress: Hertz point contact (Johnson 1985, §4.2) and the paper's line-contact variant.
#include "tdk/cam/contact.hpp"

#include <cmath>
#include <numbers>

#include "tdk/core/error.hpp"

namespace tdk::cam {

Material seed001_resin() { return {"polymer resin", 2650e6, 0.41, 1120.0, 67e6}; }          // seed 001, Table 1; [21]
Material seed001_steel() { return {"304 stainless steel", 2.05e11, 0.30, 7800.0, 137e6}; }  // Table 1; [22]

double effective_modulus(const Material& a, const Material& b) {
  return 1.0 / ((1.0 - a.nu * a.nu) / a.E + (1.0 - b.nu * b.nu) / b.E);
}

HertzPoint hertz_sphere_on_flat(double F, double R, double E_star) {
  TDK_ASSERT(F >= 0.0 && R > 0.0 && E_star > 0.0);
  HertzPoint h;
  h.a = std::cbrt(3.0 * F * R / (4.0 * E_star));
  h.p0 = h.a > 0.0 ? 3.0 * F / (2.0 * std::numbers::pi * h.a * h.a) : 0.0;
  h.delta = h.a * h.a / R;
  return h;
}

double line_contact_stress_legacy(double F, double b, double rho, double E_star) {
  // seed 001, Table 2 (reproduced exactly in ../shared/notes/design-equations.md, part 1, row 5).
  return std::sqrt(F / (std::numbers::pi * b) / rho * E_star);
}

}  // namespace tdk::cam
