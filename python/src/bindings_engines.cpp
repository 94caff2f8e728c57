// The engines as plain functions: motion laws (scalar and vectorised over NumPy arrays), the
// non-circular gear pitch-curve tools, the optimisers and the designs of experiments. Units are SI
// (m, rad, s) unless a name says otherwise, as in the C++ headers these functions wrap.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "tdk/core/run.hpp"
#include "tdk/doe/design.hpp"
#include "tdk/gears/noncircular.hpp"
#include "tdk/kinematics/motion_law.hpp"
#include "tdk/optim/minimize.hpp"

namespace py = pybind11;

namespace tdk::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

kinematics::MotionLaw law_of(const std::string& name) {
  if (auto l = kinematics::motion_law_from_string(name)) return *l;
  std::string names;
  for (const auto& n : kinematics::motion_law_names()) names += (names.empty() ? "" : ", ") + n;
  throw InputError(Problem{"", 0, 0, "law", "unknown motion law '" + name + "'", "one of: " + names});
}

py::tuple law_point(const std::string& law, double u) {
  const kinematics::LawPoint p = kinematics::evaluate(law_of(law), u);
  return py::make_tuple(p.s, p.v, p.a, p.j);
}

// S, S', S'', S''' at every u into four float64 arrays of u's size, without the GIL.
void law_points_into(kinematics::MotionLaw l, const Array& u, double* ps, double* pv, double* pa, double* pj) {
  const double* in = u.data();
  const auto n = static_cast<std::size_t>(u.size());
  py::gil_scoped_release nogil;
  for (std::size_t k = 0; k < n; ++k) {
    const kinematics::LawPoint p = kinematics::evaluate(l, in[k]);
    ps[k] = p.s;
    pv[k] = p.v;
    pa[k] = p.a;
    pj[k] = p.j;
  }
}

// S, S', S'', S''' at every u (any shape; the outputs have the same shape).
py::tuple law_points(const std::string& law, const Array& u) {
  const kinematics::MotionLaw l = law_of(law);
  std::vector<py::ssize_t> shape(u.shape(), u.shape() + u.ndim());
  Array s(shape), v(shape), a(shape), j(shape);
  law_points_into(l, u, s.mutable_data(), v.mutable_data(), a.mutable_data(), j.mutable_data());
  return py::make_tuple(s, v, a, j);
}

// The same into arrays the caller owns (NumPy's out= idiom: no allocation per call).
py::tuple law_points_out(const std::string& law, const Array& u, py::tuple out) {
  const kinematics::MotionLaw l = law_of(law);
  if (out.size() != 4) throw InputError(Problem{"", 0, 0, "out", "out must be four arrays (S, S', S'', S''')", ""});
  double* p[4];
  for (std::size_t q = 0; q < 4; ++q) {
    auto a = py::reinterpret_borrow<py::array>(out[q]);
    const bool ok = py::isinstance<py::array_t<double>>(out[q]) && a.size() == u.size() && a.writeable() &&
                    (a.flags() & py::array::c_style);
    if (!ok)
      throw InputError(
          Problem{"", 0, 0, "out", "each out array must be float64, C-contiguous, writeable and of u's size", ""});
    p[q] = static_cast<double*>(a.mutable_data());
  }
  law_points_into(l, u, p[0], p[1], p[2], p[3]);
  return out;
}

// The benchmark's reference (bench/python_bench.py): the same loop as law_points over a plain C++
// buffer into plain C++ arrays, timed inside C++ (no Python, no NumPy). Returns seconds.
// warm: the outputs are allocated and touched before the clock starts (the loop alone); otherwise
// they are allocated inside the timing, uninitialised as NumPy's are.
double reference_loop_seconds(const std::string& law, const Array& u, bool warm) {
  const kinematics::MotionLaw l = law_of(law);
  const auto n = static_cast<std::size_t>(u.size());
  if (n == 0) return 0.0;
  const std::vector<double> in(u.data(), u.data() + n);
  py::gil_scoped_release nogil;
  std::unique_ptr<double[]> s, v, a, j;
  const auto allocate = [&] {
    s.reset(new double[n]);
    v.reset(new double[n]);
    a.reset(new double[n]);
    j.reset(new double[n]);
  };
  if (warm) {
    allocate();
    for (double* p : {s.get(), v.get(), a.get(), j.get()}) std::fill(p, p + n, 0.0);
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (!warm) allocate();
  for (std::size_t k = 0; k < n; ++k) {
    const kinematics::LawPoint p = kinematics::evaluate(l, in[k]);
    s[k] = p.s;
    v[k] = p.v;
    a[k] = p.a;
    j[k] = p.j;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  volatile double sink = s[n / 2] + v[n / 2] + a[n / 2] + j[n / 2];  // the loop's results are used
  (void)sink;
  return seconds;
}

// A rise of `lift` over `span` of the independent variable x (header motion_law.hpp):
// s = h S(x/T), ds/dx = h/T S', d²s/dx² = h/T² S'', d³s/dx³ = h/T³ S'''.
py::tuple rise(const std::string& law, const Array& x, double lift, double span) {
  if (!(span > 0.0) || !std::isfinite(span))
    throw InputError(Problem{"", 0, 0, "span", "span must be positive and finite", "the rise's length in x"});
  Array u(std::vector<py::ssize_t>(x.shape(), x.shape() + x.ndim()));
  const double* in = x.data();
  double* pu = u.mutable_data();
  for (py::ssize_t k = 0; k < x.size(); ++k) pu[k] = in[k] / span;
  py::tuple r = law_points(law, u);
  const double scale[4] = {lift, lift / span, lift / (span * span), lift / (span * span * span)};
  for (int q = 0; q < 4; ++q) {
    auto a = r[static_cast<std::size_t>(q)].cast<Array>();
    double* p = a.mutable_data();
    for (py::ssize_t k = 0; k < a.size(); ++k) p[k] *= scale[q];
  }
  return r;
}

py::dict summary_dict(const Summary& s) {
  py::dict d;
  d["status"] = to_string(s.status);
  d["message"] = s.message;
  d["iterations"] = s.iterations;
  d["wall_s"] = s.wall_s;
  d["warnings"] = s.warnings;
  return d;
}

py::dict result_dict(const optim::Result& r) {
  py::dict d;
  d["x"] = py::array_t<double>(static_cast<py::ssize_t>(r.x.size()), r.x.data());
  d["f"] = r.f;
  d["evaluations"] = r.evaluations;
  d["summary"] = summary_dict(r.summary);
  return d;
}

optim::Box box_of(const std::vector<double>& lo, const std::vector<double>& hi) {
  optim::Box b{lo, hi};
  if (lo.size() != hi.size())
    throw InputError(Problem{"", 0, 0, "hi", "lo and hi differ in length", "one bound of each kind per variable"});
  if (const std::string e = b.validate(); !e.empty()) throw InputError(Problem{"", 0, 0, "lo", e, ""});
  return b;
}

py::dict curve_dict(const gears::PitchCurve& c) {
  py::dict d;
  d["theta"] = py::cast(c.theta);
  d["r"] = py::cast(c.r);
  d["dr"] = py::cast(c.dr);
  d["d2r"] = py::cast(c.d2r);
  d["turn"] = c.turn;
  d["curvature"] = py::cast(c.curvature());
  d["perimeter"] = c.perimeter();
  return d;
}

std::vector<double> as_vector(const Array& a) { return {a.data(), a.data() + a.size()}; }

py::dict design_dict(const doe::Design& d) {
  py::dict out;
  out["kind"] = doe::to_string(d.kind);
  out["name"] = d.name;
  out["coded"] = py::cast(Eigen::MatrixXd(d.coded));
  out["levels"] = d.levels;
  out["notes"] = d.notes;
  out["alpha"] = d.alpha;
  out["centre_points"] = d.centre_points;
  return out;
}

// std::invalid_argument from a design builder is the caller's input.
template <class F>
py::dict design(F&& f, const char* key) {
  try {
    return design_dict(f());
  } catch (const std::invalid_argument& e) {
    throw InputError(Problem{"", 0, 0, key, e.what(), ""});
  }
}

}  // namespace

void bind_engines(py::module_& root) {
  py::module_ m = root.def_submodule("motion", "Normalised cam motion laws (kinematics/motion_law.hpp)");
  m.def("laws", &kinematics::motion_law_names, "The motion-law names, as study files spell them.");
  m.def("evaluate", &law_point, py::arg("law"), py::arg("u"),
        "(S, S', S'', S''') of a law at normalised position u in [0, 1] (clamped); derivatives with respect to u.");
  m.def("evaluate", &law_points, py::arg("law"), py::arg("u"),
        "Vectorised: (S, S', S'', S''') as arrays of u's shape.");
  m.def("evaluate", &law_points_out, py::arg("law"), py::arg("u"), py::arg("out"),
        "Vectorised into `out`, four float64 C-contiguous arrays of u's size; returns out.");
  m.def(
      "peaks",
      [](const std::string& law) {
        const auto p = kinematics::peaks(law_of(law));
        return py::make_tuple(p.v, p.a, p.j);
      },
      py::arg("law"), "(C_v, C_a, C_j): sup |S'|, |S''|, |S'''| over 0 < u < 1 (inf for an impulse).");
  m.def("_reference_loop_seconds", &reference_loop_seconds, py::arg("law"), py::arg("u"), py::arg("warm"),
        "Benchmark reference: seconds of the same loop in plain C++ (new[] outputs, no NumPy).");
  m.def("rise", &rise, py::arg("law"), py::arg("x"), py::arg("lift"), py::arg("span"),
        "A rise of `lift` over `span` of x (x and span in s or rad, lift in m or rad): arrays "
        "(s, ds/dx, d2s/dx2, d3s/dx3) at each x, x clamped to [0, span].");

  py::module_ g = root.def_submodule("gears", "Non-circular gear pitch curves (gears/noncircular.hpp)");
  g.def(
      "pitch_pair",
      [](const Array& ratio, double a) {
        if (ratio.size() < 8) throw InputError(Problem{"", 0, 0, "ratio", "at least 8 ratio samples are needed", ""});
        for (py::ssize_t k = 0; k < ratio.size(); ++k)
          if (!(ratio.data()[k] > 0.0)) throw InputError(Problem{"", 0, 0, "ratio", "every ratio must be > 0", ""});
        if (!(a > 0.0)) throw InputError(Problem{"", 0, 0, "center_distance", "must be > 0 (m)", ""});
        const gears::PitchPair p = gears::pitch_pair(as_vector(ratio), a);
        py::dict d;
        d["center_distance"] = p.center_distance;
        d["driver"] = curve_dict(p.driver);
        d["driven"] = curve_dict(p.driven);
        d["driver_arc"] = py::cast(p.driver_arc);
        d["driven_arc"] = py::cast(p.driven_arc);
        return d;
      },
      py::arg("ratio"), py::arg("center_distance"),
      "Pitch curves of a non-circular pair from ratio samples i_j = ω1/ω2 at δ1_j = 2πj/M and centre "
      "distance a (m): {driver, driven: {theta (rad), r (m), dr (m/rad), d2r (m/rad²), turn (rad), "
      "curvature (1/m), perimeter (m)}, driver_arc, driven_arc (m)}.");
  g.def(
      "driven_angle", [](const Array& ratio) { return gears::driven_angle(as_vector(ratio)); }, py::arg("ratio"),
      "Driven angle δ2 (rad) at δ1_j = 2πj/M, j = 0..M, from ratio samples (cumulative trapezoid).");
  g.def("ellipse_ratio", py::vectorize(&gears::ellipse_ratio), py::arg("e"), py::arg("delta1"),
        "Ratio ω1/ω2 of two focal ellipses of eccentricity e at driver angle δ1 (rad).");
  g.def("ellipse_driver_radius", py::vectorize(&gears::ellipse_driver_radius), py::arg("semi_major"), py::arg("e"),
        py::arg("delta1"), "Driver pitch radius (m) of a focal ellipse with semi-major axis (m) at δ1 (rad).");
  g.def("ellipse_driven_angle", py::vectorize(&gears::ellipse_driven_angle), py::arg("e"), py::arg("delta1"),
        "Driven angle δ2 (rad) of a focal-ellipse pair at δ1 (rad).");

  py::module_ o = root.def_submodule("optim", "Optimisers (optim/minimize.hpp); objectives are Python callables");
  o.def(
      "differential_evolution",
      [](const std::function<double(const std::vector<double>&)>& f, const std::vector<double>& lo,
         const std::vector<double>& hi, int population, int generations, double f_weight, double crossover, double tol,
         std::uint64_t seed, const std::string& strategy) {
        optim::DeOptions opt;
        opt.population = population;
        opt.generations = generations;
        opt.f_weight = f_weight;
        opt.crossover = crossover;
        opt.tol = tol;
        opt.seed = seed;
        if (strategy == "rand1")
          opt.strategy = optim::DeStrategy::kRand1;
        else if (strategy != "current-to-best1")
          throw InputError(
              Problem{"", 0, 0, "strategy", "unknown strategy '" + strategy + "'", "current-to-best1 or rand1"});
        return result_dict(optim::differential_evolution(f, box_of(lo, hi), opt));
      },
      py::arg("f"), py::arg("lo"), py::arg("hi"), py::arg("population") = 0, py::arg("generations") = 300,
      py::arg("f_weight") = 0.7, py::arg("crossover") = 0.9, py::arg("tol") = 1e-10, py::arg("seed") = 1,
      py::arg("strategy") = "current-to-best1",
      "Minimises f(x) over the box [lo, hi] by differential evolution (deterministic for a seed). "
      "Returns {x, f, evaluations, summary}.");
  o.def(
      "nelder_mead",
      [](const std::function<double(const std::vector<double>&)>& f, std::vector<double> x0,
         const std::vector<double>& lo, const std::vector<double>& hi, int max_evaluations, double initial_step,
         double tol_f, double tol_x) {
        optim::NelderMeadOptions opt;
        opt.max_evaluations = max_evaluations;
        opt.initial_step = initial_step;
        opt.tol_f = tol_f;
        opt.tol_x = tol_x;
        const optim::Box b = box_of(lo, hi);
        if (x0.size() != b.size()) throw InputError(Problem{"", 0, 0, "x0", "x0 and the box differ in length", ""});
        return result_dict(optim::nelder_mead(f, std::move(x0), b, opt));
      },
      py::arg("f"), py::arg("x0"), py::arg("lo"), py::arg("hi"), py::arg("max_evaluations") = 2000,
      py::arg("initial_step") = 0.05, py::arg("tol_f") = 1e-12, py::arg("tol_x") = 1e-10,
      "Nelder–Mead simplex from x0, points clamped to [lo, hi]. Returns {x, f, evaluations, summary}.");
  o.def(
      "levenberg_marquardt",
      [](const std::function<std::vector<double>(const std::vector<double>&)>& residuals, std::vector<double> x0,
         std::size_t m, int max_iterations) {
        optim::LmOptions opt;
        opt.max_iterations = max_iterations;
        const optim::Residuals r = [&](const std::vector<double>& x, std::vector<double>& out) {
          std::vector<double> v = residuals(x);
          if (v.size() != out.size())
            throw InputError(Problem{"", 0, 0, "residuals",
                                     "the residual function returned " + std::to_string(v.size()) +
                                         " values, not m = " + std::to_string(out.size()),
                                     ""});
          out = std::move(v);
        };
        return result_dict(optim::levenberg_marquardt(r, std::move(x0), m, opt));
      },
      py::arg("residuals"), py::arg("x0"), py::arg("m"), py::arg("max_iterations") = 100,
      "Least squares Σ r_i(x)² by Levenberg–Marquardt; residuals(x) returns m values. Returns {x, f, evaluations, "
      "summary}.");

  py::module_ d = root.def_submodule("doe", "Designs of experiments in coded units (doe/design.hpp)");
  d.def("orthogonal_array_names", &doe::orthogonal_array_names);
  d.def(
      "orthogonal_array",
      [](const std::string& name) { return design([&] { return doe::orthogonal_array(name); }, "name"); },
      py::arg("name"), "A Taguchi orthogonal array (L4 … L27), levels 1..s.");
  d.def(
      "full_factorial", [](int k) { return design([&] { return doe::full_factorial(k); }, "k"); }, py::arg("k"),
      "Two-level full factorial 2^k in standard (Yates) order, coded ±1.");
  d.def(
      "fractional_factorial",
      [](int base, const std::vector<std::string>& gens) {
        return design([&] { return doe::fractional_factorial(base, gens); }, "generators");
      },
      py::arg("base"), py::arg("generators"), "Two-level fractional factorial, generators such as 'D=ABC'.");
  d.def(
      "box_behnken",
      [](int k, int centre) {
        if (k < 3 || k > 7) throw InputError(Problem{"", 0, 0, "k", "Box–Behnken designs have 3 to 7 factors", ""});
        return design([&] { return doe::box_behnken(k, centre < 0 ? doe::box_behnken_default_centre(k) : centre); },
                      "k");
      },
      py::arg("k"), py::arg("centre") = -1, "Box–Behnken design, coded -1/0/+1; centre < 0: the textbook count.");
  d.def(
      "central_composite",
      [](int k, const std::string& type, double alpha, int centre) {
        doe::CcdType t = doe::CcdType::kCircumscribed;
        if (type == "inscribed")
          t = doe::CcdType::kInscribed;
        else if (type == "face-centred")
          t = doe::CcdType::kFaceCentred;
        else if (type != "circumscribed")
          throw InputError(
              Problem{"", 0, 0, "type", "unknown type '" + type + "'", "circumscribed, inscribed or face-centred"});
        return design([&] { return doe::central_composite(k, t, alpha, centre); }, "k");
      },
      py::arg("k"), py::arg("type") = "circumscribed", py::arg("alpha") = 0.0, py::arg("centre") = 6,
      "Central composite design; alpha <= 0: rotatable.");
}

}  // namespace tdk::python
