// gisym._core: the Python module's bindings (nanobind), a thin layer over the library, as the CLI
// is. The Python package (python/gisym) checks the arrays and options and builds its objects
// on these; every computation is the library's.
#include <nanobind/eigen/dense.h>
#include <nanobind/eigen/sparse.h>
#include <nanobind/nanobind.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <atomic>
#include <memory>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "gisym/detector.h"
#include "gisym/error.h"
#include "gisym/evaluation.h"
#include "gisym/laplace_spectrum.h"
#include "gisym/laplacian.h"
#include "gisym/options.h"
#include "gisym/parallel.h"
#include "gisym/read_mesh.h"
#include "gisym/report.h"
#include "gisym/validate_mesh.h"

namespace nb = nanobind;

namespace {

using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using RowMatrixXi = Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
// NumPy arrays of any strides, seen without a copy (float64 and int32: gisym.detect converts others).
using VertexArray = nb::DRef<const Eigen::MatrixXd>;
using FaceArray = nb::DRef<const Eigen::MatrixXi>;

PyObject* error_type = nullptr;        // gisym.Error
PyObject* input_error_type = nullptr;  // gisym.InputError: what the CLI exits 3 for
PyObject* computation_error_type = nullptr;  // gisym.ComputationError: exit 4

// A flag the caller sets (from any thread) to stop a run: Detector::set_stop_flag.
struct StopFlag {
  std::atomic<bool> stop{false};
};

// One `gisym detect` run: its report and options, and the mesh when the outputs need it.
struct DetectRun {
  gisym::DetectReport report;
  gisym::DetectOptions options;
  Eigen::MatrixXd V;  // only with options.colored (symmetry-<k>.ply)
  Eigen::MatrixXi F;
};

// Options as (name, text) pairs, each set by its row of the CLI's option table.
gisym::DetectOptions parse_options(const std::vector<std::pair<std::string, std::string>>& given) {
  gisym::DetectOptions options;
  for (const auto& [name, text] : given) gisym::set_detect_option(options, name, text);
  gisym::check_option_bounds(options);
  return options;
}

// F (#F x k, k >= 3) fan-triangulated as read_mesh() does polygons: (f0, f_j, f_j+1).
Eigen::MatrixXi fan_triangles(const FaceArray& faces, gisym::ReadInfo& read) {
  const Eigen::Index k = faces.cols();
  Eigen::MatrixXi F(faces.rows() * (k - 2), 3);
  for (Eigen::Index f = 0; f < faces.rows(); ++f)
    for (Eigen::Index j = 1; j + 1 < k; ++j) F.row(f * (k - 2) + j - 1) << faces(f, 0), faces(f, j), faces(f, j + 1);
  read.polygon_faces = static_cast<int>(faces.rows());
  return F;
}

DetectRun* detect(const std::string& name, const std::optional<VertexArray>& V, const std::optional<FaceArray>& faces,
                  const std::vector<std::pair<std::string, std::string>>& given, bool eigenvectors, StopFlag& flag) {
  auto run = std::make_unique<DetectRun>();
  run->options = parse_options(given);
  {
    nb::gil_scoped_release released;
    gisym::Detector detector(run->options);
    detector.set_stop_flag(&flag.stop);
    detector.set_keep_eigenvectors(eigenvectors);
    if (V) {
      gisym::ReadInfo read;
      const Eigen::MatrixXi polygons_as_triangles = faces->cols() > 3 ? fan_triangles(*faces, read) : Eigen::MatrixXi();
      const gisym::FaceView F = faces->cols() > 3 ? gisym::FaceView(polygons_as_triangles) : gisym::FaceView(*faces);
      run->report = detector.run(name, *V, F, read);
      if (run->options.colored) run->V = *V, run->F = F;
    } else {
      run->report = detector.run(name);
      if (run->options.colored) gisym::read_mesh(name, run->V, run->F);
    }
  }
  return run.release();
}

std::tuple<RowMatrixXd, RowMatrixXi, int, int> read_mesh(const std::string& path) {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  gisym::ReadInfo info;
  {
    nb::gil_scoped_release released;
    gisym::read_mesh(path, V, F, &info);
  }
  return {V, F, info.polygon_faces, info.rejected_faces};
}

// The stiffness K and lumped areas A of a validated mesh (degenerate faces dropped first).
std::pair<Eigen::SparseMatrix<double>, Eigen::VectorXd> laplacian(const std::string& name, const Eigen::MatrixXd& V,
                                                                  Eigen::MatrixXi F, const std::string& kind) {
  if (kind != "belkin" && kind != "cotan") throw std::invalid_argument("kind: expected 'belkin' or 'cotan', got '" + kind + "'");
  nb::gil_scoped_release released;
  gisym::MeshInfo info;
  gisym::validate_mesh(name, V, F, info);
  const gisym::DetectOptions defaults;
  Eigen::SparseMatrix<double> K;
  Eigen::VectorXd A;
  if (kind == "belkin") gisym::belkin_laplacian(V, F, defaults.belkin_hs, defaults.belkin_rho, defaults.belkin_geodesic, K, A);
  else gisym::cotan_laplacian(V, F, K, A);
  return {std::move(K), std::move(A)};
}

std::pair<Eigen::VectorXd, Eigen::MatrixXd> spectrum(const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& A,
                                                     int count, double shift) {
  if (K.rows() != K.cols() || K.rows() != A.size()) throw std::invalid_argument("K must be n x n and M's diagonal n long");
  nb::gil_scoped_release released;
  Eigen::VectorXd evals;
  Eigen::MatrixXd evecs;
  gisym::laplace_spectrum(K, A, count, shift, evals, evecs);
  return {std::move(evals), std::move(evecs)};
}

std::string evaluate(const std::string& name, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                     const std::vector<Eigen::VectorXi>& maps, const std::vector<std::string>& map_names,
                     const std::string& truth_name, const Eigen::MatrixXi& pairs, int max_pairs) {
  nb::gil_scoped_release released;
  return gisym::evaluation_json(gisym::evaluate_maps(name, V, F, maps, map_names, truth_name, pairs, max_pairs));
}

std::string evaluate_on_surface(const std::string& name, const Eigen::MatrixXd& P, const std::vector<Eigen::VectorXi>& maps,
                                const std::vector<std::string>& map_names, const std::string& truth_name,
                                const Eigen::MatrixXi& pairs, int max_pairs, const std::string& surface_name,
                                const Eigen::MatrixXd& Vs, const Eigen::MatrixXi& Fs) {
  nb::gil_scoped_release released;
  return gisym::evaluation_json(
      gisym::evaluate_maps_on_surface(name, P, maps, map_names, truth_name, pairs, max_pairs, surface_name, Vs, Fs));
}

}  // namespace

NB_MODULE(_core, m) {
  m.doc() = "gisym's C++ library, as the Python package gisym uses it (see help(gisym)).";
  error_type = PyErr_NewExceptionWithDoc("gisym.Error", "A gisym failure: its message is the CLI's one-line error.",
                                         PyExc_Exception, nullptr);
  input_error_type = PyErr_NewExceptionWithDoc("gisym.InputError",
                                               "Unreadable or invalid input (the CLI's exit status 3).", error_type, nullptr);
  computation_error_type = PyErr_NewExceptionWithDoc(
      "gisym.ComputationError", "A numerical stage failed, or the run would exceed max_memory (exit status 4).",
      error_type, nullptr);
  m.attr("Error") = nb::borrow(error_type);
  m.attr("InputError") = nb::borrow(input_error_type);
  m.attr("ComputationError") = nb::borrow(computation_error_type);
  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const gisym::Error& e) {
      if (e.kind() == gisym::ErrorKind::Interrupted) PyErr_SetNone(PyExc_KeyboardInterrupt);
      else PyErr_SetString(e.kind() == gisym::ErrorKind::Input ? input_error_type : computation_error_type, e.what());
    } catch (const std::bad_alloc&) {
      PyErr_SetString(computation_error_type, "out of memory");
    }
  });

  m.def("option_specs", [] {
    std::vector<std::tuple<std::string, std::string, std::string, std::string, bool>> out;
    const gisym::DetectOptions defaults;
    for (const auto& s : gisym::detect_option_specs()) out.emplace_back(s.name, s.value_name, s.help, s.get(defaults), s.common);
    return out;
  }, "The detect options: (name, value name ('' for a flag), help, default as text, listed by --help).");
  m.def("options_as_used", [](const std::vector<std::pair<std::string, std::string>>& given) {
    const gisym::DetectOptions options = parse_options(given);
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& s : gisym::detect_option_specs()) out.emplace_back(s.name, s.get(options));
    return out;
  }, "Every option's value as text once the given (name, text) pairs are set; ValueError if one is invalid.");

  nb::class_<StopFlag>(m, "StopFlag", "Set from any thread to stop the run it was given to.")
      .def(nb::init<>())
      .def("set", [](StopFlag& f) { f.stop = true; });

  nb::class_<DetectRun>(m, "DetectRun", "One detect run: its report and maps.")
      .def_prop_ro("report_json", [](const DetectRun& r) { return gisym::report_json(r.report, r.options); })
      .def_prop_ro("maps", [](const DetectRun& r) {
        std::vector<Eigen::VectorXi> maps;
        for (const auto& s : r.report.symmetries) maps.push_back(s.map);
        return maps;
      })
      .def_prop_ro("eigenvalues", [](const DetectRun& r) { return r.report.eigenvalues; })
      .def_prop_ro("eigenvectors", [](const DetectRun& r) -> const Eigen::MatrixXd& { return r.report.eigenvectors; },
                   nb::rv_policy::reference_internal)
      .def_prop_ro("stray_note", [](const DetectRun& r) {
        return r.report.stray_components > 0 ? gisym::largest_component_note(r.report, r.options) : std::string();
      })
      .def("save", [](const DetectRun& r, const std::string& dir) {
        nb::gil_scoped_release released;
        gisym::check_output_dir(dir);
        gisym::write_outputs(dir, r.report, r.options, r.V, r.F);
      }, nb::arg("dir"));

  m.def("detect", &detect, nb::arg("name"), nb::arg("V").none(), nb::arg("F").none(), nb::arg("options"),
        nb::arg("eigenvectors"), nb::arg("stop"),
        "Detect on the file `name` (V, F None) or on V, F (name in messages); eigenvectors: keep them.");
  m.def("read_mesh", &read_mesh, nb::arg("path"), "(V, F, polygon faces, rejected faces) as gisym reads the file.");
  m.def("laplacian", &laplacian, nb::arg("name"), nb::arg("V"), nb::arg("F"), nb::arg("kind"), "(K, A) of the mesh.");
  m.def("spectrum", &spectrum, nb::arg("K"), nb::arg("A"), nb::arg("count"), nb::arg("shift"),
        "The count smallest eigenpairs of K phi = lambda diag(A) phi.");
  m.attr("default_max_pairs") = gisym::kDefaultMaxPairs;
  m.def("read_map", [](const std::string& path, int n) {
    nb::gil_scoped_release released;
    return gisym::read_vertex_map(path, n);
  }, nb::arg("path"), nb::arg("vertices"), "A symmetry-<k>.txt of a mesh of `vertices` vertices.");
  m.def("read_pairs", [](const std::string& path, int n) {
    nb::gil_scoped_release released;
    return RowMatrixXi(gisym::read_vertex_pairs(path, n));
  }, nb::arg("path"), nb::arg("vertices"), "A file of ground-truth pairs 'i j'.");
  m.def("evaluate", &evaluate, nb::arg("name"), nb::arg("V"), nb::arg("F"), nb::arg("maps"), nb::arg("map_names"),
        nb::arg("truth_name"), nb::arg("pairs"), nb::arg("max_pairs"), "gisym eval --json's text.");
  m.def("evaluate_on_surface", &evaluate_on_surface, nb::arg("name"), nb::arg("P"), nb::arg("maps"), nb::arg("map_names"),
        nb::arg("truth_name"), nb::arg("pairs"), nb::arg("max_pairs"), nb::arg("surface_name"), nb::arg("Vs"),
        nb::arg("Fs"), "gisym eval --surface --json's text.");
}
