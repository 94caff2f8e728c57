// tdk._tdk: the compiled half of the Python package. It binds
//   - the capability registry (every `tdk <noun> <verb>`, run in-process on a study held in memory,
//     its tables and SVG figures captured as they are written),
//   - the error types (tdk::InputError -> tdk.InputError with file, line, column, key, hint),
//   - the engines as plain functions (bindings_engines.cpp) and the DEM engine (bindings_dem.cpp).
// The Python package (python/tdk/) builds its typed results on top.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <variant>
#include <vector>

#include "bindings.hpp"
#include "tdk/app/capability.hpp"
#include "tdk/core/error.hpp"
#include "tdk/version.hpp"

namespace py = pybind11;

namespace tdk::python {

py::dict problem_dict(const Problem& p) {
  py::dict d;
  d["file"] = p.file;
  d["line"] = p.line;
  d["column"] = p.column;
  d["key"] = p.key;
  d["message"] = p.message;
  d["hint"] = p.hint;
  return d;
}

py::object table_columns(const Table& t) {
  // One NumPy array per column: float64 where every cell is a number (integers included: a CSV
  // reader sees them the same way), int64 where every cell is an integer, else a list of str.
  py::dict out;
  const std::size_t n = t.size();
  for (std::size_t c = 0; c < t.columns().size(); ++c) {
    bool all_int = n > 0, all_num = true;
    for (const auto& row : t.rows()) {
      if (std::holds_alternative<std::string>(row[c])) all_num = false;
      if (!std::holds_alternative<long long>(row[c])) all_int = false;
    }
    if (all_int) {
      py::array_t<long long> a(static_cast<py::ssize_t>(n));
      auto* p = a.mutable_data();
      for (std::size_t i = 0; i < n; ++i) p[i] = std::get<long long>(t.rows()[i][c]);
      out[py::str(t.columns()[c])] = a;
    } else if (all_num) {
      py::array_t<double> a(static_cast<py::ssize_t>(n));
      auto* p = a.mutable_data();
      for (std::size_t i = 0; i < n; ++i) {
        const Cell& x = t.rows()[i][c];
        p[i] = std::holds_alternative<double>(x) ? std::get<double>(x) : static_cast<double>(std::get<long long>(x));
      }
      out[py::str(t.columns()[c])] = a;
    } else {
      py::list l;
      for (const auto& row : t.rows()) l.append(cell_text(row[c]));
      out[py::str(t.columns()[c])] = l;
    }
  }
  return out;
}

namespace {

// One verb of the registry, in-process. The study comes as text (from a file, a string or a dict:
// the Python side reads or writes it) and `name` stands for it in messages and for the folder
// relative paths resolve against. Returns what the verb produced; summary.json's content is `json`.
py::dict run_verb(const std::string& noun, const std::string& verb, std::optional<std::string> text,
                  std::optional<std::string> name, const io::Overrides& overrides,
                  const std::map<std::string, std::string>& options, std::optional<std::string> out_dir,
                  std::uint64_t seed, int threads) {
  app::Capture capture;
  app::Invocation inv;
  if (name) inv.study = *name;
  inv.study_text = std::move(text);
  inv.overrides = overrides;
  inv.options = options;
  inv.write_files = out_dir.has_value();
  if (out_dir) inv.out_dir = *out_dir;
  inv.capture = &capture;
  inv.run.seed = seed;
  inv.run.threads = threads;
  app::VerbResult r;
  {
    py::gil_scoped_release nogil;  // the run touches no Python object
    r = app::run_verb(noun, verb, inv);
  }
  py::dict d;
  d["exit_code"] = r.exit_code;
  d["outcome"] = r.outcome == app::Outcome::kOk                  ? "ok"
                 : r.outcome == app::Outcome::kFailsRequirements ? "fails-requirements"
                                                                 : "not-converged";
  d["json"] = r.json.dump();
  d["text"] = r.text;
  d["files"] = r.files;
  py::list tables;
  for (const auto& [file, t] : capture.tables)
    tables.append(py::make_tuple(file, py::cast(t.columns()), table_columns(t)));
  d["tables"] = tables;
  py::list svgs;
  for (const auto& [file, svg] : capture.svgs) svgs.append(py::make_tuple(file, svg));
  d["svgs"] = svgs;
  return d;
}

py::list capabilities() {
  py::list out;
  for (const auto& c : app::registry()) {
    py::list verbs;
    for (const auto& v : c.verbs) {
      py::list flags;
      for (const auto& f : v.flags) flags.append(py::make_tuple(f.name, f.key, f.help));
      verbs.append(py::make_tuple(v.name, v.help, flags, v.takes_study));
    }
    out.append(py::make_tuple(c.name, c.help, verbs));
  }
  return out;
}

}  // namespace
}  // namespace tdk::python

PYBIND11_MODULE(_tdk, m) {
  using namespace tdk::python;
  m.doc() = "The compiled core of the tdk package (pybind11 over libtdk). Use the `tdk` package instead.";
  m.attr("__version__") = std::string(tdk::kVersion);

  // tdk.InputError and tdk.RuntimeError live in tdk/_errors.py (pure Python, so that they pickle and
  // subclass normally); C++ exceptions are translated into them here.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const tdk::InputError& e) {
      py::list problems;
      for (const auto& q : e.problems()) problems.append(problem_dict(q));
      py::object cls = py::module_::import("tdk._errors").attr("InputError");
      PyErr_SetObject(cls.ptr(), py::make_tuple(e.what(), problems).ptr());
    } catch (const tdk::RuntimeError& e) {
      py::object cls = py::module_::import("tdk._errors").attr("RuntimeError");
      PyErr_SetString(cls.ptr(), e.what());
    } catch (const tdk::Cancelled&) {
      PyErr_SetNone(PyExc_KeyboardInterrupt);
    }
  });

  m.def("run_verb", &run_verb, py::arg("noun"), py::arg("verb"), py::arg("text"), py::arg("name"), py::arg("overrides"),
        py::arg("options"), py::arg("out_dir"), py::arg("seed"), py::arg("threads"),
        "Runs `tdk <noun> <verb>` in-process on a study given as TOML text; returns a dict with exit_code, "
        "outcome, json (summary.json's text), text, files, tables [(file, columns, {column: array})] and "
        "svgs [(file, svg)]. Files are written only when out_dir is given.");
  m.def("capabilities", &capabilities,
        "Every capability: [(noun, help, [(verb, help, [(flag, key, help)], takes_study)])]");

  bind_engines(m);
  bind_dem(m);
}
