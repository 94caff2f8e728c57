// The run loop of run.hpp: advance to the next event (record, frame, checkpoint, poll), hand it to
// the observer, stop cleanly on a cancel, a non-finite value or a blow-up.
#include "tdk/dem/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "tdk/core/error.hpp"
#include "tdk/dem/engine.hpp"
#include "tdk/dem/spec.hpp"

namespace tdk::dem {
namespace {

/// Steps in `interval` seconds at time step dt, at least 1.
long steps_of(double interval, double dt) { return std::max(1L, static_cast<long>(std::llround(interval / dt))); }

/// The next multiple of `every` after `step` (every >= 1).
long next_multiple(long step, long every) { return (step / every + 1) * every; }

/// The largest |v| dt / r of any particle: how far (in radii) the fastest particle moves in a step.
double largest_step_fraction(const State& s, double dt) {
  double f = 0.0;
  for (std::size_t p = 0; p < s.size(); ++p) f = std::max(f, std::sqrt(norm2(s.v[p])) * dt / s.r[p]);
  return f;
}

/// Particles whose centre lies outside the model's domain box.
long outside_domain(const Model& m, const State& s) {
  long n = 0;
  for (const Vec3& x : s.x)
    n += (x.x < m.domain_lo.x || x.y < m.domain_lo.y || x.z < m.domain_lo.z || x.x > m.domain_hi.x ||
          x.y > m.domain_hi.y || x.z > m.domain_hi.z)
             ? 1
             : 0;
  return n;
}

}  // namespace

RunOptions run_options(const DemSpec& spec, const tdk::RunOptions& base) {
  RunOptions o;
  static_cast<tdk::RunOptions&>(o) = base;
  const double dt = spec.model.dt;
  o.end_step = static_cast<long>(std::llround(spec.duration / dt));
  o.record_every = steps_of(spec.record_interval, dt);
  o.frame_every = spec.output_interval > 0 ? steps_of(spec.output_interval, dt) : 0;
  o.checkpoint_every = spec.checkpoint_every;
  return o;
}

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::kCompleted: return "completed";
    case RunStatus::kCancelled: return "cancelled";
    case RunStatus::kNonFinite: return "failed-nonfinite";
    case RunStatus::kBlowUp: return "failed-blowup";
  }
  return "unknown";
}

std::string Summary::brief() const {
  std::string b =
      fmt::format("{}: {} steps to t = {:.6g} s ({:.3g} s wall)", to_string(status), steps(), simulated_s, wall_s);
  if (checkpoints > 0) b += fmt::format(", {} checkpoint{}", checkpoints, checkpoints == 1 ? "" : "s");
  if (!warnings.empty()) b += fmt::format(", {} warning{}", warnings.size(), warnings.size() == 1 ? "" : "s");
  return b;
}

Summary run(const Model& model, State& s, const RunOptions& o, Observer& obs) {
  TDK_ASSERT(o.record_every >= 1 && o.poll_every >= 1 && o.frame_every >= 0 && o.checkpoint_every >= 0);
  const auto t0 = std::chrono::steady_clock::now();
  const double dt = model.dt;
  const long end = std::max(o.end_step, s.step);
  const long frame_every = o.frame_every > 0 ? o.frame_every : std::max(1L, end);
  const int threads = std::max(1, o.threads);
  Summary sum;
  sum.first_step = s.step;

  // --- Events of the current step, in a fixed order: record, frame, checkpoint ---
  const auto on = [&](long every) { return every > 0 && s.step % every == 0; };
  long offered = -1;  // the step last offered to the observer (a state is offered once)
  const auto checkpoint = [&] {
    if (offered == s.step) return;
    offered = s.step;
    std::string name = obs.checkpoint(model, s);
    if (name.empty()) return;  // not kept
    sum.last_checkpoint = std::move(name);
    sum.last_checkpoint_step = s.step;
    ++sum.checkpoints;
  };
  // A state is never checkpointed at the step it started from (it is already kept wherever it came from).
  const auto events = [&] {
    const bool last = s.step == end;
    if (on(o.record_every) || last) {
      obs.record(model, s);
      ++sum.records;
    }
    if (on(frame_every) || last) {
      obs.frame(model, s);
      ++sum.frames;
    }
    if (s.step != sum.first_step && (on(o.checkpoint_every) || (last && o.checkpoint_at_end))) checkpoint();
  };
  const auto where = [&] { return fmt::format("t = {:.6g} s (step {})", static_cast<double>(s.step) * dt, s.step); };
  const auto last_good = [&] {
    return sum.last_checkpoint_step >= 0
               ? fmt::format("the last checkpoint is {} (step {})", sum.last_checkpoint, sum.last_checkpoint_step)
               : std::string("no checkpoint was kept before it");
  };

  // --- Time loop: advance to the next event or poll, then handle it ---
  events();
  while (s.step < end) {
    if (o.cancelled()) {
      if (o.checkpoint_at_end) checkpoint();
      sum.status = RunStatus::kCancelled;
      sum.message = fmt::format("cancelled at {}; {}", where(), last_good());
      break;
    }
    long next = std::min(
        {end, next_multiple(s.step, o.record_every), next_multiple(s.step, frame_every), s.step + o.poll_every});
    if (o.checkpoint_every > 0) next = std::min(next, next_multiple(s.step, o.checkpoint_every));
    if (!advance(model, s, next - s.step, threads)) {
      sum.status = RunStatus::kNonFinite;
      sum.message =
          fmt::format("a position or velocity became non-finite by {}; the run stopped; {}", where(), last_good());
      break;
    }
    const double f = largest_step_fraction(s, dt);
    if (f > o.blowup_step_fraction) {
      sum.status = RunStatus::kBlowUp;
      sum.message = fmt::format(
          "blow-up at {}: a particle moves {:.3g} of its radius per step (limit {:g}); the run "
          "stopped; {}",
          where(), f, o.blowup_step_fraction, last_good());
      break;
    }
    events();
    o.report(static_cast<double>(s.step) / static_cast<double>(std::max(1L, end)),
             fmt::format("t = {:.4f} s of {:.4g} s", static_cast<double>(s.step) * dt, static_cast<double>(end) * dt));
  }
  if (sum.status == RunStatus::kCompleted)
    sum.message = fmt::format("completed {} steps to {}", s.step - sum.first_step, where());
  // Numerical trouble that did not stop the run.
  if (const long out = outside_domain(model, s); out > 0)
    sum.warnings.push_back(
        fmt::format("{} of {} particles ended outside the domain box (binned at its faces: the "
                    "neighbour search slows as they gather there)",
                    out, s.size()));
  sum.last_step = s.step;
  sum.simulated_s = static_cast<double>(s.step) * dt;
  sum.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sum;
}

}  // namespace tdk::dem
