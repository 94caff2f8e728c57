#pragma once
// The contact-model table: every law of each role under the keyword a study names it by, in the
// order of its enum (as LAMMPS' gran_sub_mod_register.cpp lists its sub-models). Everything that
// depends on which law a pair uses is generated from these lists: the per-contact dispatch of every
// (normal, rolling) pair, the touching test, the stored energy, whether history is kept, the
// interaction gap, the default damping and the keywords the study parser accepts. Adding a law:
// write its policy (contact.hpp explains the interface), add its enum value, add it below.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tdk/dem/contact.hpp"
#include "tdk/dem/models/common.hpp"
#include "tdk/dem/models/policies.hpp"

namespace tdk::dem {

template <class... L>
struct Laws {
  static constexpr std::size_t kCount = sizeof...(L);
};

// ---- The table ----
using NormalLaws = Laws<HertzNormal, LinearNormal, JkrNormal, EepaNormal>;     // NormalModel order
using RollingLaws = Laws<NoRolling, CdtRolling, EpsdRolling>;                  // RollingModel order
using DampingLaws = Laws<models::HertzMindlinDamping, models::LinearDamping>;  // DampingModel order

namespace detail {

using ContactFn = ContactOut (*)(const PairParams&, const ContactIn&, double, Vec3&, double*);
using TouchingFn = bool (*)(const PairParams&, double, double, const double*);
using EnergyFn = double (*)(const PairParams&, double, double, const double*);
using ParamsFn = double (*)(const PairParams&);
using DampingFn = DampingModel (*)(const PairParams&);

template <class N, class R>
ContactOut contact_of(const PairParams& p, const ContactIn& c, double dt, Vec3& shear, double* aux) {
  return contact_forces<N, R>(p, c, dt, shear, aux);
}
template <class N, class... R>
constexpr std::array<ContactFn, sizeof...(R)> contact_row(Laws<R...>) {
  return {&contact_of<N, R>...};
}
template <class... N>
constexpr auto contact_table(Laws<N...>) {
  return std::array<std::array<ContactFn, RollingLaws::kCount>, sizeof...(N)>{contact_row<N>(RollingLaws{})...};
}
template <class... L>
constexpr std::array<const char*, sizeof...(L)> keywords(Laws<L...>) {
  return {L::kKeyword...};
}
template <class... L>
constexpr bool in_enum_order(Laws<L...>) {
  std::size_t k = 0;
  return ((static_cast<std::size_t>(L::kId) == k++) && ...);
}
template <class... N>
constexpr std::array<bool, sizeof...(N)> normal_aux(Laws<N...>) {
  return {N::kUsesAux...};
}
template <class... R>
constexpr std::array<bool, sizeof...(R)> rolling_aux(Laws<R...>) {
  return {R::kUsesAux...};
}

inline constexpr auto kContact = contact_table(NormalLaws{});
inline constexpr auto kTouching = []<class... N>(Laws<N...>) {
  return std::array<TouchingFn, sizeof...(N)>{&N::touching...};
}(NormalLaws{});
inline constexpr auto kEnergy = []<class... N>(Laws<N...>) {
  return std::array<EnergyFn, sizeof...(N)>{&N::energy...};
}(NormalLaws{});
inline constexpr auto kGap = []<class... N>(Laws<N...>) {
  return std::array<ParamsFn, sizeof...(N)>{&N::interaction_gap...};
}(NormalLaws{});
inline constexpr auto kDefaultDamping = []<class... N>(Laws<N...>) {
  return std::array<DampingFn, sizeof...(N)>{&N::default_damping...};
}(NormalLaws{});
inline constexpr auto kDampingCoefficient = []<class... D>(Laws<D...>) {
  return std::array<double (*)(double), sizeof...(D)>{&D::coefficient...};
}(DampingLaws{});
inline constexpr auto kNormalAux = normal_aux(NormalLaws{});
inline constexpr auto kRollingAux = rolling_aux(RollingLaws{});

static_assert(in_enum_order(NormalLaws{}), "NormalLaws must list the laws in NormalModel order");
static_assert(in_enum_order(RollingLaws{}), "RollingLaws must list the laws in RollingModel order");
static_assert(DampingLaws::kCount == static_cast<std::size_t>(DampingModel::kAuto),
              "DampingLaws in DampingModel order");

}  // namespace detail

/// One contact's forces with the laws its pair names (the engine's per-contact kernel, mesh walls).
inline ContactOut models_contact(const PairParams& p, const ContactIn& c, double dt, Vec3& shear, double* aux) {
  return detail::kContact[static_cast<std::size_t>(p.normal)][static_cast<std::size_t>(p.rolling)](p, c, dt, shear,
                                                                                                   aux);
}
/// Is the contact active (its normal law's test)?
inline bool models_touching(const PairParams& p, double delta, double r_eff, const double* aux) {
  return detail::kTouching[static_cast<std::size_t>(p.normal)](p, delta, r_eff, aux);
}
/// Elastic energy stored in the contact (J).
inline double models_energy(const PairParams& p, double delta, double r_eff, const double* aux) {
  return detail::kEnergy[static_cast<std::size_t>(p.normal)](p, delta, r_eff, aux);
}
/// Does the pair's normal or rolling law keep ContactAux history?
inline bool models_uses_aux(const PairParams& p) {
  return detail::kNormalAux[static_cast<std::size_t>(p.normal)] ||
         detail::kRollingAux[static_cast<std::size_t>(p.rolling)];
}
/// Largest gap at which the pair's normal law still acts (m).
inline double models_interaction_gap(const PairParams& p) {
  return detail::kGap[static_cast<std::size_t>(p.normal)](p);
}
/// The damping law a pair uses: its own, or its normal law's default.
inline DampingModel models_damping(const PairParams& p) {
  return p.damping == DampingModel::kAuto ? detail::kDefaultDamping[static_cast<std::size_t>(p.normal)](p) : p.damping;
}
/// The dashpot coefficient c of damping law d for restitution e (models/common.hpp).
inline double damping_coefficient(DampingModel d, double restitution) {
  return detail::kDampingCoefficient[static_cast<std::size_t>(d)](restitution);
}

/// The study keywords of each role, in enum order ("hertz", "linear", ...).
inline std::vector<std::string> normal_keywords() {
  const auto k = detail::keywords(NormalLaws{});
  return {k.begin(), k.end()};
}
inline std::vector<std::string> rolling_keywords() {
  const auto k = detail::keywords(RollingLaws{});
  return {k.begin(), k.end()};
}
inline std::vector<std::string> damping_keywords() {
  const auto k = detail::keywords(DampingLaws{});
  return {k.begin(), k.end()};
}
/// The enum value of a keyword (nullopt for one not in the table).
template <class Enum>
std::optional<Enum> law_of(const std::vector<std::string>& keywords, std::string_view keyword) {
  for (std::size_t k = 0; k < keywords.size(); ++k)
    if (keywords[k] == keyword) return static_cast<Enum>(k);
  return std::nullopt;
}

}  // namespace tdk::dem
