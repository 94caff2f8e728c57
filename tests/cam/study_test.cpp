// A cam study through the library alone (no CLI, no registry): the spec from a study file, the run
// and its requirement checks, and the audit of the study against the cam end-effector paper.
#include <gtest/gtest.h>

#include <cmath>

#include <fmt/format.h>

#include "tdk/cam/paper_audit.hpp"
#include "tdk/cam/study.hpp"

namespace tdk::cam {
namespace {

CamSpec spec_of(const std::string& toml) {
  io::Study st = io::Study::parse(toml, "t.toml");
  CamSpec s = parse_spec(st);
  st.finish();
  return s;
}

TEST(CamStudy, ASelfLockingCamFailsBothStressChecksAsSelfLocking) {
  // lift 100 mm on r_m = 10 mm: tan γ = 5, cos γ − μ sin γ < 0. N is infinite, so the stress is
  // too; before, the run reported p0 = 0.00 MPa and passed both stress checks.
  const CamRun r = run(spec_of("[cam]\nlift_mm = 100\n"));
  ASSERT_TRUE(r.forces.self_locking);
  for (const char* id : {"contact.cam_material", "contact.ball_material"}) {
    const Check* c = r.checks.find(id);
    ASSERT_NE(c, nullptr) << id;
    EXPECT_FALSE(c->pass) << id;
    EXPECT_NE(c->note.find("self-locking"), std::string::npos) << c->note;
  }
  EXPECT_FALSE(r.checks.find("cam.not_self_locking")->pass);
  EXPECT_FALSE(std::isfinite(r.hertz.p0));
  // The summary line names every failure.
  EXPECT_NE(r.checks.brief().find("contact.cam_material = not finite"), std::string::npos) << r.checks.brief();
}

TEST(CamStudy, AFullRiseOfEveryLawEndsAtTheRiseAngleWithoutAVelocityJump) {
  // A full rise over 150°: the end angle is exact and the end joint matches the law's own
  // continuity (cycloidal and poly4567 C2, constant acceleration C1), never a rounding-level
  // velocity jump.
  for (const char* law : {"cycloidal", "poly4567", "constant_acceleration", "poly345", "modified_sine"}) {
    const CamSpec s = spec_of(std::string("[cam]\nrise_angle_deg = 150\nrise_law = \"") + law +
                              "\"\n[[schedule]]\nfrom_spacing_mm = 25\nto_spacing_mm = 50\n");
    const CamRun r = run(s);
    ASSERT_EQ(r.schedules.size(), 1u);
    const Schedule& sc = r.schedules[0];
    EXPECT_EQ(sc.phi_to, s.geometry.rise_angle) << law;  // exact, not 149.991°
    EXPECT_EQ(sc.phi_from, 0.0) << law;
    // No velocity jump: at most rounding of the law's S'(1) = 0 (modified sine: 2e-18 m/s).
    EXPECT_LE(sc.max_velocity_jump, 1e-12 * sc.peaks.v) << law;
    for (const auto& j : sc.joints) EXPECT_GE(j.continuity, 1) << law << ": " << j.text();
  }
}

TEST(CamStudy, AngleForLiftInvertsTheLawToRoundingEverywhere) {
  // Constant acceleration has a closed-form inverse: u = sqrt(q/2) below 1/2, 1 − sqrt((1 − q)/2)
  // above, with q = s/h and 1 − q = (h − s)/h. Tolerance 4e-16 of the rise angle: bisection to the
  // last bit of u and one rounding of 1 − u.
  CamGeometry g;
  g.rise_law = kinematics::MotionLaw::kConstantAcceleration;
  for (double q : {1e-9, 0.1, 0.3, 0.5, 0.7, 0.9, 1.0 - 1e-6, 1.0 - 1e-12}) {
    const double s = q * g.lift;
    const double u = s / g.lift <= 0.5 ? std::sqrt(s / g.lift / 2.0) : 1.0 - std::sqrt((g.lift - s) / g.lift / 2.0);
    EXPECT_NEAR(angle_for_lift(g, s) / g.rise_angle, u, 4e-16) << q;
  }
}

TEST(CamStudy, TheAuditIsComputedFromTheStudy) {
  const Audit paper = seed001_cam_audit();
  const Audit cyc = seed001_cam_audit(spec_of("[cam]\nrise_law = \"cycloidal\"\n"));
  // The law is named from the study, and every reason agrees with its verdict.
  EXPECT_NE(cyc.find("cam.pressure_angle_mean")->quantity.find("cycloidal law"), std::string::npos);
  for (const Audit* a : {&paper, &cyc})
    for (const auto& row : a->rows) {
      if (row.verdict == Verdict::kDiffers) {
        EXPECT_EQ(row.reason.find("agrees within"), std::string::npos) << row.id << ": " << row.reason;
      }
      if (row.verdict == Verdict::kAgrees) {
        EXPECT_EQ(row.reason.find("differs by"), std::string::npos) << row.id << ": " << row.reason;
      }
    }
  // Velocity at s = 2.5 mm: the cycloidal law is not the paper's harmonic one, so the row differs
  // and says by how much.
  const AuditRow* v = cyc.find("cam.velocity_jump_s2_5");
  EXPECT_EQ(v->verdict, Verdict::kDiffers);
  EXPECT_NE(v->reason.find(fmt::format("{:+.1f} %", v->difference_percent())), std::string::npos) << v->reason;
  // Table 2's line-contact stress uses the study's legacy g: σ ∝ sqrt(F) ∝ sqrt(1/g).
  const Audit g = seed001_cam_audit(spec_of("[contact]\nlegacy_g_m_per_s2 = 9.80665\n"));
  EXPECT_NEAR(g.find("cam.table2_stress_72_50")->computed / paper.find("cam.table2_stress_72_50")->computed,
              std::sqrt(10.0 / 9.80665), 1e-12);
  EXPECT_NE(g.find("cam.table2_stress_72_50")->quantity.find("g = 9.80665"), std::string::npos);
}

}  // namespace
}  // namespace tdk::cam
