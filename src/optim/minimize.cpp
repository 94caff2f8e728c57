#include "tdk/optim/minimize.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include <fmt/format.h>
#include <Eigen/Dense>

#include "tdk/optim/random.hpp"

namespace tdk::optim {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
double safe(double v) { return std::isfinite(v) ? v : std::numeric_limits<double>::max(); }
}  // namespace

std::string Box::validate() const {
  if (lo.size() != hi.size()) return fmt::format("box has {} lower and {} upper bounds", lo.size(), hi.size());
  for (std::size_t i = 0; i < lo.size(); ++i)
    if (!(hi[i] > lo[i])) return fmt::format("hi[{}] = {} is not above lo[{}] = {}", i, hi[i], i, lo[i]);
  return {};
}

void Box::clamp(std::vector<double>& x) const {
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::clamp(x[i], lo[i], hi[i]);
}

namespace {
// One DE loop for both forms. `eval` returns (objective, violation); with `eps_on` false every
// violation is 0 and the comparisons reduce to the objective alone (the plain DE, bit for bit).
struct Fv {
  double f, v;
};
// ε-level comparison (Takahama & Sakai 2006): both within ε (or equally violated) → the objective
// decides; otherwise the smaller violation. "a strictly better than b" is !eps_better_or_equal(b, a)
// (objectives are finite: safe() maps NaN and ±inf to the largest double).
bool eps_better_or_equal(const Fv& a, const Fv& b, double eps) {
  if ((a.v <= eps && b.v <= eps) || a.v == b.v) return a.f <= b.f;
  return a.v < b.v;
}

template <class Eval>
Result de_loop(const Eval& eval, const Box& box, const DeOptions& o, bool eps_on, double* best_violation) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = box.size();
  // At least 4: the mutation draws up to three individuals distinct from the target.
  const int np = std::max(4, o.population > 0 ? o.population : std::max(20, static_cast<int>(10 * n)));
  const auto unp = static_cast<std::size_t>(np);
  Result res;

  // Initial population: given individuals first, the rest uniform in the box (stream 0).
  std::vector<std::vector<double>> pop(unp, std::vector<double>(n));
  std::vector<Fv> fit(unp);
  for (std::size_t k = 0; k < unp; ++k) {
    if (k < o.initial.size() && o.initial[k].size() == n) {
      pop[k] = o.initial[k];
      box.clamp(pop[k]);
      continue;
    }
    for (std::size_t i = 0; i < n; ++i)
      pop[k][i] = box.lo[i] + (box.hi[i] - box.lo[i]) * counter_uniform(o.seed, 0, k * n + i);
  }
#pragma omp parallel for num_threads(std::max(1, o.threads)) schedule(static)
  for (int k = 0; k < np; ++k) fit[static_cast<std::size_t>(k)] = eval(pop[static_cast<std::size_t>(k)]);
  res.evaluations = np;

  // ε level: the violation of the θ-th best individual at the start, shrunk as (1 − t/Tc)^cp to 0 at
  // generation Tc (Takahama & Sakai 2006); the plain DE keeps ε = 0 and never sees a violation.
  double eps0 = 0.0;
  if (eps_on) {
    std::vector<double> v(unp);
    for (std::size_t k = 0; k < unp; ++k) v[k] = fit[k].v;
    std::sort(v.begin(), v.end());
    const auto th = std::min(unp - 1, static_cast<std::size_t>(o.eps_theta * static_cast<double>(unp)));
    eps0 = v[th];
  }
  const int tc = std::max(1, static_cast<int>(o.eps_generations * o.generations));
  auto eps_at = [&](int gen) {
    if (!eps_on || gen >= tc) return 0.0;
    return eps0 * std::pow(1.0 - static_cast<double>(gen) / tc, o.eps_cp);
  };
  auto best_of = [&](double eps) {
    std::size_t b = 0;
    for (std::size_t k = 1; k < unp; ++k)
      if (!eps_better_or_equal(fit[b], fit[k], eps)) b = k;
    return b;
  };

  // Generations: every trial depends only on the previous generation and on counter draws
  // (stream = generation + 1, index = individual × (n + 4) + slot), so threads cannot change it.
  std::vector<std::vector<double>> trial(unp, std::vector<double>(n));
  std::vector<Fv> tfit(unp);
  int gen = 0;
  bool converged = false, cancelled = false;
  for (; gen < o.generations; ++gen) {
    if (o.cancel && o.cancel->load(std::memory_order_relaxed)) {
      cancelled = true;
      break;
    }
    const double eps = eps_at(gen);
    const std::size_t best = best_of(eps);
    // Converged: the population's objective has collapsed and (ε-DE) nobody violates anything.
    double fmax = fit[0].f, vmax = fit[0].v;
    for (const auto& x : fit) {
      fmax = std::max(fmax, x.f);
      vmax = std::max(vmax, x.v);
    }
    if (vmax <= 0.0 && eps <= 0.0 && fmax - fit[best].f <= o.tol * (1.0 + std::abs(fit[best].f))) {
      converged = true;
      break;
    }
    const auto stream = static_cast<std::uint64_t>(gen) + 1;
    for (std::size_t k = 0; k < unp; ++k) {
      const std::uint64_t base = k * (n + 4);
      auto pick = [&](std::uint64_t slot, std::size_t avoid1, std::size_t avoid2) {
        std::size_t r = static_cast<std::size_t>(counter_bits(o.seed, stream, base + slot) % unp);
        while (r == avoid1 || r == avoid2) r = (r + 1) % unp;
        return r;
      };
      const std::size_t r1 = pick(0, k, k), r2 = pick(1, k, r1);
      const std::size_t jrand = static_cast<std::size_t>(counter_bits(o.seed, stream, base + 2) % n);
      // DE/rand/1: the base vector is a third random individual (slot 3), distinct from k, r1, r2.
      std::size_t r3 = k;
      if (o.strategy == DeStrategy::kRand1) {
        r3 = static_cast<std::size_t>(counter_bits(o.seed, stream, base + 3) % unp);
        while (r3 == k || r3 == r1 || r3 == r2) r3 = (r3 + 1) % unp;
      }
      for (std::size_t i = 0; i < n; ++i) {
        const double u = counter_uniform(o.seed, stream, base + 4 + i);
        double v = pop[k][i];
        if (u < o.crossover || i == jrand)
          v = o.strategy == DeStrategy::kRand1
                  ? pop[r3][i] + o.f_weight * (pop[r1][i] - pop[r2][i])
                  : pop[k][i] + o.f_weight * (pop[best][i] - pop[k][i]) + o.f_weight * (pop[r1][i] - pop[r2][i]);
        // Out of the box: halfway back towards the parent (keeps the search inside).
        if (v < box.lo[i]) v = 0.5 * (box.lo[i] + pop[k][i]);
        if (v > box.hi[i]) v = 0.5 * (box.hi[i] + pop[k][i]);
        trial[k][i] = v;
      }
    }
#pragma omp parallel for num_threads(std::max(1, o.threads)) schedule(static)
    for (int k = 0; k < np; ++k) tfit[static_cast<std::size_t>(k)] = eval(trial[static_cast<std::size_t>(k)]);
    res.evaluations += np;
    for (std::size_t k = 0; k < unp; ++k)
      if (eps_better_or_equal(tfit[k], fit[k], eps)) {
        pop[k].swap(trial[k]);
        fit[k] = tfit[k];
      }
  }
  const std::size_t best = best_of(0.0);
  res.x = pop[best];
  res.f = fit[best].f;
  if (best_violation) *best_violation = fit[best].v;
  res.summary.iterations = gen;
  res.summary.status = cancelled ? Status::kCancelled : converged ? Status::kConverged : Status::kNotConverged;
  res.summary.message = cancelled   ? fmt::format("interrupted after {} generations", gen)
                        : converged ? fmt::format("population collapsed after {} generations", gen)
                                    : fmt::format("generation limit {} reached", o.generations);
  res.summary.wall_s = seconds_since(t0);
  return res;
}
}  // namespace

Result differential_evolution(const Objective& f, const Box& box, const DeOptions& o) {
  auto eval = [&f](const std::vector<double>& x) { return Fv{safe(f(x)), 0.0}; };
  return de_loop(eval, box, o, false, nullptr);
}

ConstrainedResult differential_evolution_eps(const ConstrainedObjective& f, const Box& box, const DeOptions& o) {
  auto eval = [&f](const std::vector<double>& x) {
    const auto [obj, viol] = f(x);
    return Fv{safe(obj), std::isfinite(viol) ? std::max(0.0, viol) : std::numeric_limits<double>::max()};
  };
  ConstrainedResult r;
  static_cast<Result&>(r) = de_loop(eval, box, o, true, &r.violation);
  return r;
}

Result nelder_mead(const Objective& f, std::vector<double> x0, const Box& box, const NelderMeadOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = x0.size();
  Result res;
  box.clamp(x0);
  std::vector<std::vector<double>> s(n + 1, x0);
  std::vector<double> fs(n + 1);
  for (std::size_t i = 0; i < n; ++i) {
    const double w = box.hi[i] - box.lo[i];
    double step = o.initial_step * w;
    if (s[i + 1][i] + step > box.hi[i]) step = -step;
    s[i + 1][i] += step;
  }
  long ev = 0;
  auto eval = [&](std::vector<double>& x) {
    box.clamp(x);
    ++ev;
    return safe(f(x));
  };
  for (std::size_t i = 0; i <= n; ++i) fs[i] = eval(s[i]);
  std::vector<std::size_t> idx(n + 1);
  std::vector<double> c(n), xr(n), xe(n), xc(n);
  bool converged = false, cancelled = false;
  long it = 0;
  while (ev < o.max_evaluations) {
    if (o.cancel && o.cancel->load(std::memory_order_relaxed)) {
      cancelled = true;
      break;
    }
    ++it;
    // Order the simplex; stop when both its values and its size have shrunk.
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return fs[a] < fs[b]; });
    const std::size_t ib = idx[0], iw = idx[n], isw = idx[n - 1];
    double size = 0.0;
    for (std::size_t k = 0; k <= n; ++k)
      for (std::size_t i = 0; i < n; ++i) size = std::max(size, std::abs(s[k][i] - s[ib][i]) / (box.hi[i] - box.lo[i]));
    if (fs[iw] - fs[ib] <= o.tol_f * (1.0 + std::abs(fs[ib])) && size <= o.tol_x) {
      converged = true;
      break;
    }
    if (size <= o.tol_x * 1e-3) {
      converged = true;
      break;
    }
    std::fill(c.begin(), c.end(), 0.0);
    for (std::size_t k = 0; k <= n; ++k)
      if (k != iw)
        for (std::size_t i = 0; i < n; ++i) c[i] += s[k][i] / static_cast<double>(n);
    // Reflect, expand, contract or shrink (coefficients 1, 2, 0.5, 0.5).
    for (std::size_t i = 0; i < n; ++i) xr[i] = c[i] + (c[i] - s[iw][i]);
    const double fr = eval(xr);
    if (fr < fs[ib]) {
      for (std::size_t i = 0; i < n; ++i) xe[i] = c[i] + 2.0 * (c[i] - s[iw][i]);
      const double fe = eval(xe);
      if (fe < fr) {
        s[iw] = xe;
        fs[iw] = fe;
      } else {
        s[iw] = xr;
        fs[iw] = fr;
      }
    } else if (fr < fs[isw]) {
      s[iw] = xr;
      fs[iw] = fr;
    } else {
      const bool outside = fr < fs[iw];
      for (std::size_t i = 0; i < n; ++i)
        xc[i] = outside ? c[i] + 0.5 * (xr[i] - c[i]) : c[i] + 0.5 * (s[iw][i] - c[i]);
      const double fc = eval(xc);
      if (fc < std::min(fr, fs[iw])) {
        s[iw] = xc;
        fs[iw] = fc;
      } else {
        for (std::size_t k = 0; k <= n; ++k) {
          if (k == ib) continue;
          for (std::size_t i = 0; i < n; ++i) s[k][i] = s[ib][i] + 0.5 * (s[k][i] - s[ib][i]);
          fs[k] = eval(s[k]);
        }
      }
    }
  }
  const auto ib = static_cast<std::size_t>(std::min_element(fs.begin(), fs.end()) - fs.begin());
  res.x = s[ib];
  res.f = fs[ib];
  res.evaluations = ev;
  res.summary.iterations = it;
  res.summary.status = cancelled ? Status::kCancelled : converged ? Status::kConverged : Status::kNotConverged;
  res.summary.message = cancelled   ? std::string("interrupted")
                        : converged ? std::string("simplex converged")
                                    : fmt::format("evaluation limit {} reached", o.max_evaluations);
  res.summary.wall_s = seconds_since(t0);
  return res;
}

Result levenberg_marquardt(const Residuals& rf, std::vector<double> x, std::size_t m, const LmOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = x.size();
  Result res;
  std::vector<double> r(m), rp(m), rm(m), xt(n);
  Eigen::MatrixXd J(m, n);
  Eigen::VectorXd rv(m);
  auto sumsq = [](const std::vector<double>& v) {
    double s = 0.0;
    for (double e : v) s += e * e;
    return s;
  };
  rf(x, r);
  long ev = 1;
  double fx = sumsq(r), lambda = 1e-3;
  bool converged = false;
  int it = 0;
  for (; it < o.max_iterations; ++it) {
    // Central-difference Jacobian.
    for (std::size_t j = 0; j < n; ++j) {
      const double h = o.fd_step * std::max(1.0, std::abs(x[j]));
      xt = x;
      xt[j] = x[j] + h;
      rf(xt, rp);
      xt[j] = x[j] - h;
      rf(xt, rm);
      ev += 2;
      for (std::size_t i = 0; i < m; ++i)
        J(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = (rp[i] - rm[i]) / (2 * h);
    }
    for (std::size_t i = 0; i < m; ++i) rv(static_cast<Eigen::Index>(i)) = r[i];
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * rv;
    if (g.lpNorm<Eigen::Infinity>() <= o.tol_grad * std::max(1.0, fx)) {
      converged = true;
      break;
    }
    // Damped step; raise λ until the sum of squares falls.
    bool stepped = false;
    for (int tries = 0; tries < 30; ++tries) {
      Eigen::MatrixXd Aug = JtJ;
      for (Eigen::Index j = 0; j < static_cast<Eigen::Index>(n); ++j) Aug(j, j) += lambda * std::max(JtJ(j, j), 1e-30);
      const Eigen::VectorXd dx = Aug.ldlt().solve(-g);
      for (std::size_t j = 0; j < n; ++j) xt[j] = x[j] + dx(static_cast<Eigen::Index>(j));
      rf(xt, rp);
      ++ev;
      const double ft = sumsq(rp);
      if (std::isfinite(ft) && ft < fx) {
        double rel = 0.0;
        for (std::size_t j = 0; j < n; ++j)
          rel = std::max(rel, std::abs(dx(static_cast<Eigen::Index>(j))) / std::max(1e-300, std::abs(x[j]) + 1e-12));
        x = xt;
        r = rp;
        const double dec = fx - ft;
        fx = ft;
        lambda = std::max(lambda / 3.0, 1e-15);
        stepped = true;
        if (rel <= o.tol_step || dec <= 1e-15 * fx) converged = true;
        break;
      }
      lambda *= 4.0;
    }
    if (!stepped || converged) {
      converged = true;  // no decrease possible: a (local) minimum to working precision
      break;
    }
  }
  res.x = x;
  res.f = fx;
  res.evaluations = ev;
  res.summary.iterations = it;
  res.summary.status = converged ? Status::kConverged : Status::kNotConverged;
  res.summary.message = converged ? "converged" : "iteration limit reached";
  res.summary.wall_s = seconds_since(t0);
  return res;
}

}  // namespace tdk::optim
