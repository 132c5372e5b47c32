// The Python module rotpatch._rotpatch (wrapped by python/rotpatch/__init__.py): the method on
// numpy arrays, with the options of `rotpatch run` by their configuration keys or flag names,
// the GIL released while the library works, and failures raised with the CLI's messages
// (docs/python.md).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "cli/cli_common.h"
#include "cli/run_config.h"
#include "exporters/export_fabrication.h"
#include "exporters/schedule.h"
#include "fabrication/fabricate.h"
#include "fabrication/fabrication_io.h"
#include "fabrication/run_input.h"
#include "fabrication/verify.h"
#include "geometry/core/atomic_file.h"
#include "geometry/core/version.h"
#include "geometry/fitting/patch_fit.h"
#include "geometry/fitting/profile_fit.h"
#include "geometry/input/input_surface.h"
#include "geometry/model/quad_region.h"
#include "geometry/pipeline/pipeline.h"
#include "geometry/pipeline/run_output.h"

namespace py = pybind11;
using nlohmann::json;

namespace rotpatch::python {

namespace {

namespace fs = std::filesystem;

// The exception classes of the module (created at import, never freed).
PyObject* gError = nullptr;       // rotpatch.Error (a RuntimeError): the method failed
PyObject* gInputError = nullptr;  // rotpatch.InputError (Error and ValueError): bad input

[[noreturn]] void raise(const Status& st) {
  const std::string m = cli::withoutStagingPaths(st.message());
  switch (st.code()) {
    case ErrorCode::kInvalidInput:
    case ErrorCode::kIo:
      PyErr_SetString(gInputError, m.c_str());
      break;
    case ErrorCode::kInterrupted:
      PyErr_SetString(PyExc_KeyboardInterrupt, m.c_str());
      break;
    default:
      PyErr_SetString(gError, m.c_str());
  }
  throw py::error_already_set();
}

[[noreturn]] void raiseInput(const std::string& message) { raise(Status::invalidInput(message)); }

template <class T>
T unwrap(Result<T> r) {
  if (!r) raise(r.status());
  return std::move(r.value());
}

void check(const Status& st) {
  if (!st) raise(st);
}

/// Runs `work` (which returns a Status) without the GIL; a C++ exception becomes kInternal.
template <class F>
Status withoutGil(F&& work) {
  py::gil_scoped_release release;
  try {
    return work();
  } catch (const std::exception& e) {
    return Status::internal(e.what());
  }
}

// JSON <-> Python through the json module's text (exact for the numbers rotpatch writes).
py::object toPython(const json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

/// A Python value as JSON for the option `name`: numpy scalars as Python numbers; NaN,
/// infinities and what JSON cannot hold are bad input.
json fromPython(const std::string& name, py::handle o) {
  py::object v = py::reinterpret_borrow<py::object>(o);
  if (py::isinstance(v, py::module_::import("numpy").attr("generic"))) v = v.attr("item")();
  if (py::isinstance<py::float_>(v) && !std::isfinite(v.cast<double>()))
    raiseInput(name + ": must be finite, got " + py::repr(v).cast<std::string>());
  std::string text;
  try {
    text = py::module_::import("json").attr("dumps")(v, py::arg("allow_nan") = false).cast<std::string>();
  } catch (py::error_already_set&) {
    raiseInput(name + ": expected a number, a string or true/false, got " +
               py::repr(v.get_type()).cast<std::string>());
  }
  return json::parse(text);
}

Result<json> readJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Status::io(path + ": cannot be opened for reading");
  std::stringstream s;
  s << in.rdbuf();
  try {
    return json::parse(s.str());
  } catch (const json::exception&) {
    return Status::internal(path + ": not valid JSON");
  }
}

/// A directory of its own under the system's temporary directory, removed at the end.
class ScratchDir {
 public:
  ScratchDir() {
    static std::atomic<int> counter{0};
    path_ = (fs::temp_directory_path() /
             ("rotpatch-py-" + std::to_string(::getpid()) + "-" + std::to_string(counter++)))
                .string();
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// Progress for Python: calls `callback(stage, fraction)` (with the GIL; a stage's 0 and 1
/// always, in between at most every 50 ms) and stops the work when it returns False or raises,
/// or when Ctrl-C arrived (seen on the thread that called the module, or raised in the callback).
class PythonProgress : public Progress {
 public:
  explicit PythonProgress(py::object callback)
      : callback_(std::move(callback)), caller_(std::this_thread::get_id()) {}
  void report(const std::string& stage, double fraction) override {
    if (cancelled_) return;
    const bool onCaller = std::this_thread::get_id() == caller_;
    if (callback_.is_none() && !onCaller) return;
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    const bool edge = fraction <= 0.0 || fraction >= 1.0 || stage != lastStage_;
    if (!edge && now - last_ < std::chrono::milliseconds(50)) return;
    last_ = now;
    lastStage_ = stage;
    py::gil_scoped_acquire gil;
    if (onCaller && PyErr_CheckSignals() != 0) {
      PyErr_Clear();
      cancelled_ = true;
      return;
    }
    if (callback_.is_none()) return;
    try {
      py::object r = callback_(stage, fraction);
      if (py::isinstance<py::bool_>(r) && !r.cast<bool>()) cancelled_ = true;
    } catch (py::error_already_set& e) {
      // Ctrl-C during the callback stops the run as Ctrl-C during the work does.
      if (!e.matches(PyExc_KeyboardInterrupt))
        error_ = std::make_unique<py::error_already_set>(std::move(e));
      cancelled_ = true;
    }
  }
  bool cancelled() const override { return cancelled_; }
  /// Re-raises what the callback raised, if it did (call with the GIL).
  void rethrow() {
    if (error_) {
      std::unique_ptr<py::error_already_set> e = std::move(error_);
      throw std::move(*e);
    }
  }

 private:
  py::object callback_;
  std::thread::id caller_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point last_{};
  std::string lastStage_;
  std::atomic<bool> cancelled_{false};
  std::unique_ptr<py::error_already_set> error_;
};

// ---------------------------------------------------------------------------------------------
// Options: every key of `rotpatch config --print`, by its key ("segmentation.eps_s"), its flag
// without dashes ("eps_s" for --eps-s, "tol" for --tol) or the last part of its key when that is
// unique. Each function takes the tables it may set: run every table but pictures (the module
// writes no files), fabricate [fabrication], export [export].

using Scope = std::vector<std::string>;  // table prefixes ("fabrication.")

bool inScope(const cli::ConfigOption& o, const Scope& scope) {
  for (const auto& p : scope)
    if (o.key.rfind(p, 0) == 0) return true;
  return false;
}

std::string flagName(const cli::ConfigOption& o) {
  std::string n = o.flag.size() > 2 ? o.flag.substr(2) : "";
  for (char& c : n)
    if (c == '-') c = '_';
  return n;
}

/// The option called `name` among those of `scope` (nullptr if none or ambiguous).
const cli::ConfigOption* findOption(const std::string& name, const Scope& scope) {
  const auto& all = cli::configOptions();
  for (const auto& o : all)
    if (inScope(o, scope) && o.key == name) return &o;
  for (const auto& o : all)
    if (inScope(o, scope) && !o.flag.empty() && flagName(o) == name) return &o;
  const cli::ConfigOption* found = nullptr;
  for (const auto& o : all) {
    if (!inScope(o, scope) || o.key.size() <= name.size() + 1) continue;
    if (o.key.compare(o.key.size() - name.size(), name.size(), name) == 0 &&
        o.key[o.key.size() - name.size() - 1] == '.') {
      if (found) return nullptr;  // ambiguous: the key is needed
      found = &o;
    }
  }
  return found;
}

std::vector<std::string> optionNames(const Scope& scope) {
  std::vector<std::string> names;
  for (const auto& o : cli::configOptions()) {
    if (!inScope(o, scope)) continue;
    names.push_back(o.key);
    if (!o.flag.empty()) names.push_back(flagName(o));
  }
  return names;
}

/// A tolerance given as a number: the CLI's bare number (a length in the input's unit).
json toleranceValue(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) raiseInput("tolerance: expected \"1%\", \"20mm\" or a number");
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::int_>(v)) return py::str(v).cast<std::string>();
  if (PyNumber_Check(v.ptr())) {
    const py::float_ f(py::reinterpret_borrow<py::object>(v));
    return py::repr(f).cast<std::string>();
  }
  raiseInput("tolerance: expected \"1%\", \"20mm\" or a number, got " +
             py::repr(v.get_type()).cast<std::string>());
}

/// Applies `options` to `config`; returns the keys set. `what` names the function in messages.
std::set<std::string> applyOptions(cli::RunConfig& config, const py::dict& options,
                                   const Scope& scope, const std::string& what) {
  std::set<std::string> keys;
  for (const auto& [k, v] : options) {
    const std::string name = py::str(k).cast<std::string>();
    const cli::ConfigOption* o = findOption(name, scope);
    if (!o) {
      if (const cli::ConfigOption* other = findOption(name, {""}))
        raiseInput(name + ": an option of " +
                   (other->key.rfind("fabrication.", 0) == 0 ? std::string("rotpatch.fabricate")
                    : other->key.rfind("export.", 0) == 0    ? std::string("rotpatch.export")
                    : other->key.rfind("pictures.", 0) == 0  ? std::string("the CLI only")
                                                             : std::string("rotpatch.run")) +
                   " (" + other->key + "), not of " + what);
      raiseInput("unknown option '" + name + "'" + cli::didYouMean(name, optionNames(scope)) +
                 "; rotpatch.options() lists them");
    }
    const json value = o->key == "options.tolerance" ? toleranceValue(v) : fromPython(name, v);
    const std::string problem = o->set(config, value);
    if (!problem.empty()) raiseInput(name + ": " + problem);
    keys.insert(o->key);
  }
  return keys;
}

const Scope kRunScope = {"input.", "cad.", "segmentation.", "optimization.", "tessellation.",
                         "post_processing.", "options.", "fabrication.", "export."};
const Scope kFabricationScope = {"fabrication."};
const Scope kExportScope = {"export."};

/// The configuration of run(): defaults, the options, the tolerance.
cli::RunConfig runConfig(const py::dict& options, const py::object& tolerance) {
  cli::RunConfig config;
  py::dict all;
  for (const auto& [k, v] : options) all[k] = v;
  if (!tolerance.is_none()) {
    if (all.contains("tolerance")) raiseInput("tolerance: given twice");
    all["tolerance"] = tolerance;
  }
  std::set<std::string> keys = applyOptions(config, all, kRunScope, "rotpatch.run");
  if (keys.count("fabrication.enabled"))
    raiseInput("fabricate: call rotpatch.fabricate(result) and rotpatch.export(...) instead");
  // As the CLI: an explicit eps_s runs once at that value, without the tolerance search.
  if (keys.count("segmentation.eps_s") && !keys.count("options.tolerance_search"))
    config.pipeline.toleranceSearch.enabled = false;
  check(exporters::validateExportOptions(config.exportOptions));
  return config;
}

// ---------------------------------------------------------------------------------------------
// Meshes between numpy and PolygonSoup.

std::string shapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

geometry::PolygonSoup soupFrom(const py::handle& Vin, const py::handle& Fin) {
  const py::array Va = py::array::ensure(Vin);
  const py::array Fa = py::array::ensure(Fin);
  if (!Va) raiseInput("V: expected an array of shape (n, 3)");
  if (!Fa) raiseInput("F: expected an integer array of shape (m, 3) or (m, 4)");
  if (Va.ndim() != 2 || Va.shape(1) != 3)
    raiseInput("V: expected an array of shape (n, 3), got shape " + shapeText(Va));
  if (Fa.ndim() != 2 || Fa.shape(1) < 3)
    raiseInput("F: expected an array of shape (m, 3) or (m, 4), got shape " + shapeText(Fa));
  if (Va.shape(0) == 0) raiseInput("V: no vertices");
  if (Fa.shape(0) == 0) raiseInput("F: no faces");
  const char kindV = Va.dtype().kind(), kindF = Fa.dtype().kind();
  if (kindV != 'f' && kindV != 'i' && kindV != 'u')
    raiseInput("V: expected numbers, got dtype " + py::str(Va.dtype()).cast<std::string>());
  if (kindF != 'i' && kindF != 'u')
    raiseInput("F: expected integer vertex indices, got dtype " +
               py::str(Fa.dtype()).cast<std::string>());
  const auto V = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(Va);
  const auto F = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(Fa);
  geometry::PolygonSoup soup;
  auto v = V.unchecked<2>();
  for (py::ssize_t i = 0; i < v.shape(0); ++i) {
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(v(i, k)))
        raiseInput("V: vertex " + std::to_string(i) + " is not finite (" +
                   py::repr(py::float_(v(i, k))).cast<std::string>() + ")");
    soup.points.emplace_back(v(i, 0), v(i, 1), v(i, 2));
  }
  auto f = F.unchecked<2>();
  for (py::ssize_t i = 0; i < f.shape(0); ++i) {
    std::vector<int> face;
    for (py::ssize_t k = 0; k < f.shape(1); ++k) {
      const long long idx = f(i, k);
      if (idx == -1) continue;  // padding of mixed polygons
      if (idx < 0 || idx >= v.shape(0))
        raiseInput("F: face " + std::to_string(i) + " names vertex " + std::to_string(idx) +
                   " of " + std::to_string(v.shape(0)));
      face.push_back(static_cast<int>(idx));
    }
    if (face.size() < 3)
      raiseInput("F: face " + std::to_string(i) + " has fewer than 3 vertices");
    soup.faces.push_back(std::move(face));
  }
  return soup;
}

py::array_t<double> verticesOf(const geometry::PolygonSoup& soup) {
  py::array_t<double> out({static_cast<py::ssize_t>(soup.points.size()), py::ssize_t{3}});
  auto o = out.mutable_unchecked<2>();
  for (size_t i = 0; i < soup.points.size(); ++i)
    for (int k = 0; k < 3; ++k) o(static_cast<py::ssize_t>(i), k) = soup.points[i][k];
  return out;
}

py::array_t<long long> facesOf(const geometry::PolygonSoup& soup) {
  size_t width = 3;
  for (const auto& f : soup.faces) width = std::max(width, f.size());
  py::array_t<long long> out(
      {static_cast<py::ssize_t>(soup.faces.size()), static_cast<py::ssize_t>(width)});
  auto o = out.mutable_unchecked<2>();
  for (size_t i = 0; i < soup.faces.size(); ++i)
    for (size_t k = 0; k < width; ++k)
      o(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(k)) =
          k < soup.faces[i].size() ? soup.faces[i][k] : -1;
  return out;
}

// ---------------------------------------------------------------------------------------------
// run

/// What run() returns: the quad mesh in input units, with its rows and patches, and the report.
struct RunResult {
  std::string name;
  fabrication::FabricationInput quadMesh;
  json patches, report, config;
  bool converged = true;      ///< every patch within eps_s
  bool toleranceMet = true;   ///< within the tolerance both ways (true without one)
  std::vector<std::string> warnings;
};

py::array_t<long long> rowsOf(const fabrication::FabricationInput& in) {
  const auto m = static_cast<py::ssize_t>(in.mesh.faces.size());
  py::array_t<long long> out({m, py::ssize_t{2}});
  auto o = out.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < m; ++i) {
    const auto f = static_cast<size_t>(i);
    const bool transition = in.faceTransition[f] || in.facePatch[f] < 0;
    o(i, 0) = transition ? -1 : in.facePatch[f];
    o(i, 1) = transition ? -1 : in.faceRow[f];
  }
  return out;
}

/// The input's bounding-box diagonal in its own unit (as `rotpatch run`).
double inputDiagonal(const geometry::InputSurface& in) {
  Eigen::AlignedBox3d box;
  for (auto v : in.mesh.vertices()) box.extend(toEigen(in.mesh.point(v)));
  return in.transform.lengthToInput(box.diagonal().norm());
}

std::string percent(double fraction) {
  std::ostringstream s;
  s.precision(3);
  s << fraction * 100 << "%";
  return s.str();
}

RunResult run(const py::object& V, const py::object& F, const py::object& tolerance,
              const py::dict& options, const py::object& progress, const std::string& name) {
  const cli::RunConfig cfg = runConfig(options, tolerance);
  const cli::Tolerance tol = unwrap(cli::parseTolerance(cfg.tolerance));
  geometry::PolygonSoup soup = soupFrom(V, F);
  PythonProgress prog(progress);
  RunResult out;
  out.name = name;
  const Status failed = withoutGil([&]() -> Status {
    auto in = geometry::makeInputSurface(std::move(soup), name, cfg.check);
    if (!in) return in.status();
    out.warnings = in->report.warnings;
    const double diagonal = inputDiagonal(in.value());
    geometry::PipelineOptions po = cfg.pipeline;
    po.tolerance = cli::resolveTolerance(tol, diagonal, cli::unitInMm(cfg.fabrication.units));
    if (!(po.tolerance < 1))
      return Status::invalidInput(name + ": tolerance '" + cfg.tolerance +
                                  "' is not below the input's diagonal (" +
                                  std::to_string(diagonal) + ")");
    po.edgeLength = cfg.edgeLength > 0 ? in->transform.lengthToNormalized(cfg.edgeLength) : 0.0;
    po.progress = &prog;
    auto res = geometry::runPipeline(in.value(), po);
    if (!res) return res.status();
    const geometry::RunStatistics& stats = res->stats;
    out.converged = res->layout.converged;
    if (!res->layout.converged) out.warnings.push_back(name + ": " + res->layout.message);
    const geometry::SymmetryDetection& sym = res->symmetry;
    if (po.symmetry == geometry::SymmetryMode::kAuto && !sym.found)
      out.warnings.push_back(name + ": no mirror symmetry found (best error " +
                             std::to_string(sym.error) + ")");
    if (po.symmetry != geometry::SymmetryMode::kNone &&
        po.symmetry != geometry::SymmetryMode::kAuto && sym.error > po.symmetryTolerance)
      out.warnings.push_back(name + ": the surface is not symmetric about the " +
                             std::string(1, sym.axis) + " plane (error " +
                             std::to_string(sym.error) +
                             " of the diagonal); the result is made symmetric");
    out.toleranceMet = stats.toleranceMet;
    if (!stats.toleranceMet)
      out.warnings.push_back(name + ": tolerance " + percent(stats.tolerance) +
                             " of the diagonal NOT met: Hausdorff " +
                             percent(stats.deviation.hausdorff()) + "; kept the closest result");
    // The run's files, read back as `rotpatch fabricate RUNDIR` reads them: the same rows.
    ScratchDir dir;
    ROTPATCH_RETURN_IF_ERROR(geometry::writeQuadMesh(dir.file("quadmesh.obj"), res->mesh, in->transform));
    ROTPATCH_RETURN_IF_ERROR(geometry::writePatchesJson(dir.file("patches.json"), res->assembly,
                                                        res->grids, in->transform));
    ROTPATCH_RETURN_IF_ERROR(geometry::writeReportJson(dir.file("report.json"), stats, diagonal));
    auto q = fabrication::readFabricationInput(dir.path());
    if (!q) return q.status();
    out.quadMesh = std::move(q.value());
    out.quadMesh.name = name;
    auto patches = readJsonFile(dir.file("patches.json"));
    if (!patches) return patches.status();
    auto report = readJsonFile(dir.file("report.json"));
    if (!report) return report.status();
    out.patches = std::move(patches.value());
    out.report = std::move(report.value());
    return Status::ok();
  });
  prog.rethrow();
  check(failed);
  out.config = cli::configToJson(cfg);
  return out;
}

// ---------------------------------------------------------------------------------------------
// fit

py::tuple vec(const Vec3& v) { return py::make_tuple(v.x(), v.y(), v.z()); }

/// As `rotpatch fit --json` (cli/cmd_fit.cpp): delta_g with its axis and uniqueness on the whole
/// surface; for a disk with four corners (given as input vertex indices, or the four sharpest
/// boundary turns) delta_b with its patch, or patch_note saying why not.
py::dict fit(const py::object& V, const py::object& F, const py::object& corners,
             const std::string& name) {
  geometry::PolygonSoup soup = soupFrom(V, F);
  std::array<long, 4> given{};
  const bool haveCorners = !corners.is_none();
  if (haveCorners) {
    std::vector<long> c;
    try {
      c = corners.cast<std::vector<long>>();
    } catch (const py::cast_error&) {
      raiseInput("corners: expected four vertex indices");
    }
    if (c.size() != 4) raiseInput("corners: expected four vertex indices, got " + std::to_string(c.size()));
    std::copy(c.begin(), c.end(), given.begin());
  }
  geometry::GeneralFit g;
  geometry::Normalization tf;
  Result<geometry::PatchFit> patch = Status::internal("no corners");
  std::array<int, 4> ordered{};
  std::vector<int> vmap;
  std::string note;
  check(withoutGil([&]() -> Status {
    auto in = geometry::makeInputSurface(std::move(soup), name);
    if (!in) return in.status();
    tf = in->transform;
    vmap = in->report.vertexMap;
    // The corners as vertices of the repaired mesh, or detected.
    std::array<int, 4> c{};
    bool haveQuad = true;
    if (haveCorners) {
      for (int k = 0; k < 4; ++k) {
        if (given[k] < 0 || given[k] >= static_cast<long>(vmap.size()))
          return Status::invalidInput(name + ": corner " + std::to_string(given[k]) +
                                      " is not a vertex index (0 to " +
                                      std::to_string(vmap.size() - 1) + ")");
        if (vmap[given[k]] < 0)
          return Status::invalidInput(name + ": corner " + std::to_string(given[k]) +
                                      " was removed by the repair (unused vertex)");
        c[k] = vmap[given[k]];
      }
    } else {
      auto detected = geometry::detectCorners(in->mesh);
      if (detected) c = *detected;
      else note = detected.status().message(), haveQuad = false;
    }
    if (haveQuad) {
      auto q = geometry::makeQuadRegion(in->mesh, c, &ordered);
      if (!q) {
        if (haveCorners) return Status::invalidInput(name + ": corners: " + q.status().message());
        note = q.status().message();
      } else {
        patch = geometry::fitPatch(q.value());
        if (!patch) note = patch.status().message();
      }
    }
    geometry::GeneralFitOptions go;
    go.uniqueness = true;
    g = geometry::fitGeneral(geometry::makeGeneralFitInput(in->mesh), go);
    return Status::ok();
  }));
  py::dict d;
  d["delta_g"] = g.axis.valid ? py::object(py::float_(g.deltaG)) : py::object(py::none());
  if (g.axis.valid) {
    d["axis_point"] = vec(tf.toInput(g.axis.axis.project(Vec3::Zero())));
    d["axis_direction"] = vec(g.axis.axis.direction);
    d["uniqueness"] = g.uniqueness;
  }
  if (!patch) {
    d["patch_note"] = note;
    return d;
  }
  const geometry::RotationalPatch& rp = patch->patch;
  py::list cj;  // input index of each corner: the first input vertex the repair mapped to it
  for (int k = 0; k < 4; ++k) {
    long id = -1;
    for (size_t i = 0; i < vmap.size() && id < 0; ++i)
      if (vmap[i] == ordered[static_cast<size_t>(k)]) id = static_cast<long>(i);
    cj.append(id);
  }
  const geometry::PatchFitOptions fitOptions;
  d["corners"] = cj;
  d["delta_b"] = patch->deltaB;  // the mean over the samples (Eq. 7's sum / their number)
  d["delta_b_samples"] = (fitOptions.nu + 1) * (fitOptions.nv + 1);
  d["delta_b_other_orientation"] = patch->deltaBOther;
  py::list ctrl;
  const MatX3& cp = rp.profile.controlPoints();
  for (int i = 0; i < cp.rows(); ++i) ctrl.append(vec(tf.toInput(cp.row(i).transpose())));
  py::dict pd;
  pd["axis_point"] = vec(tf.toInput(geometry::Line3{rp.axisPoint, rp.axisDir}.project(Vec3::Zero())));
  pd["axis_direction"] = vec(rp.axisDir);
  pd["angle0"] = rp.angle0;
  pd["angle1"] = rp.angle1;
  pd["profile_control_points"] = ctrl;
  pd["orientation"] = patch->orientation;
  d["patch"] = pd;
  return d;
}

// ---------------------------------------------------------------------------------------------
// fabricate, verify, export

struct Fabrication {
  std::shared_ptr<fabrication::FabricationModel> model;
  cli::RunConfig config;  ///< its fabrication and export tables are those used
};

fabrication::FabricationInput quadMeshFrom(const py::object& source, const std::string& name) {
  if (py::isinstance<RunResult>(source)) return source.cast<const RunResult&>().quadMesh;
  if (py::isinstance<py::tuple>(source) || py::isinstance<py::list>(source)) {
    py::sequence s = source;
    if (s.size() < 2 || s.size() > 3)
      raiseInput("fabricate: expected a run result, (V, F), (V, F, rows) or a path");
    geometry::PolygonSoup soup = soupFrom(s[0], s[1]);
    if (s.size() == 3) {
      const py::array ra = py::array::ensure(s[2]);
      if (!ra || ra.ndim() != 2 || ra.shape(1) != 2 ||
          ra.shape(0) != static_cast<py::ssize_t>(soup.faces.size()))
        raiseInput("rows: expected an integer array of shape (" +
                   std::to_string(soup.faces.size()) + ", 2) (patch, row per face)" +
                   (ra ? ", got shape " + shapeText(ra) : std::string()));
      const auto rows = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(ra);
      auto r = rows.unchecked<2>();
      std::vector<std::vector<int>> faces = std::move(soup.faces);
      soup.faces.clear();
      for (size_t i = 0; i < faces.size(); ++i) {
        const auto p = r(static_cast<py::ssize_t>(i), 0), j = r(static_cast<py::ssize_t>(i), 1);
        soup.addFace(faces[i], p < 0 || j < 0 ? "transition"
                                              : "row_" + std::to_string(p) + "_" + std::to_string(j));
      }
    }
    Result<fabrication::FabricationInput> in = Status::internal("not run");
    check(withoutGil([&] {
      in = fabrication::makeFabricationInput(std::move(soup), {}, name);
      return Status::ok();
    }));
    return unwrap(std::move(in));
  }
  if (py::isinstance<py::str>(source) || py::hasattr(source, "__fspath__")) {
    const std::string path = py::module_::import("os").attr("fspath")(source).cast<std::string>();
    Result<fabrication::FabricationInput> in = Status::internal("not run");
    check(withoutGil([&] {
      in = fabrication::readFabricationInput(path);
      return Status::ok();
    }));
    return unwrap(std::move(in));
  }
  raiseInput("fabricate: expected a run result, (V, F), (V, F, rows) or a path, got " +
             py::repr(source.get_type()).cast<std::string>());
}

Fabrication fabricate(const py::object& source, const py::dict& options, const std::string& name) {
  Fabrication out;
  // A run's result brings its own units and fabrication options (its config).
  if (py::isinstance<RunResult>(source)) {
    const json& rc = source.cast<const RunResult&>().config;
    json tables = json::object();
    for (const char* t : {"fabrication", "export"})
      if (rc.contains(t)) tables[t] = rc[t];
    if (tables.contains("fabrication")) tables["fabrication"].erase("enabled");
    check(cli::applyConfigJson(out.config, tables, "run result"));
  }
  applyOptions(out.config, options, kFabricationScope, "rotpatch.fabricate");
  const fabrication::FabricationInput input = quadMeshFrom(source, name);
  Result<fabrication::FabricationModel> model = Status::internal("not run");
  check(withoutGil([&] {
    model = fabrication::fabricate(input, out.config.fabrication);
    return Status::ok();
  }));
  out.model = std::make_shared<fabrication::FabricationModel>(unwrap(std::move(model)));
  return out;
}

py::list classesOf(const Fabrication& f) {
  py::list l;
  for (const auto& c : f.model->classes) {
    py::dict d;
    d["id"] = c.id;
    d["kind"] = fabrication::partKindName(c.kind);
    d["count"] = c.count();
    d["prototype"] = c.prototypePart >= 0
                         ? py::object(py::str(f.model->parts[static_cast<size_t>(c.prototypePart)].id))
                         : py::object(py::none());
    d["max_residual_mm"] = c.maxResidualMm;
    l.append(d);
  }
  return l;
}

py::list partsOf(const Fabrication& f) {
  py::list l;
  for (const auto& p : f.model->parts) {
    py::dict d;
    d["id"] = p.id;
    d["kind"] = fabrication::partKindName(p.kind);
    d["class"] = p.classIndex >= 0
                     ? py::object(py::str(f.model->classes[static_cast<size_t>(p.classIndex)].id))
                     : py::object(py::none());
    d["patch"] = p.patch;
    d["row"] = p.row;
    d["position"] = p.position;
    l.append(d);
  }
  return l;
}

py::dict totalsOf(const exporters::ScheduleTotals& t) {
  py::dict d;
  d["panel_classes"] = t.panelClasses;
  d["panels"] = t.panels;
  d["node_classes"] = t.nodeClasses;
  d["nodes"] = t.nodes;
  d["beam_classes"] = t.beamClasses;
  d["beams"] = t.beams;
  d["web_classes"] = t.webClasses;
  d["webs"] = t.webs;
  d["panel_area_m2"] = t.panelAreaM2;
  d["beam_length_m"] = t.beamLengthM;
  d["web_length_m"] = t.webLengthM;
  return d;
}

py::dict totalsOf(const Fabrication& f) {
  exporters::ScheduleInput in;
  in.model = f.model.get();
  return totalsOf(exporters::scheduleTotals(in));
}

py::tuple verify(const py::object& source) {
  fabrication::VerificationReport rep;
  if (py::isinstance<Fabrication>(source)) {
    const Fabrication& f = source.cast<const Fabrication&>();
    check(withoutGil([&] {
      rep = fabrication::verifyCongruence(*f.model);
      return Status::ok();
    }));
  } else if (py::isinstance<py::str>(source) || py::hasattr(source, "__fspath__")) {
    const std::string dir = py::module_::import("os").attr("fspath")(source).cast<std::string>();
    Result<fabrication::VerificationReport> r = Status::internal("not run");
    check(withoutGil([&] {
      r = fabrication::verifyFabrication(dir);
      return Status::ok();
    }));
    rep = unwrap(std::move(r));
  } else {
    raiseInput("verify: expected a Fabrication or a FABDIR path, got " +
               py::repr(source.get_type()).cast<std::string>());
  }
  py::dict d;
  d["classes_checked"] = rep.classesChecked;
  d["members_checked"] = rep.membersChecked;
  d["max_residual_mm"] = rep.maxResidualMm;
  py::list v;
  for (const auto& x : rep.violations) v.append(x.message);
  d["violations"] = v;
  return py::make_tuple(rep.ok(), d);
}

py::dict exportFabrication(const Fabrication& f, const std::string& dir, const py::dict& options) {
  cli::RunConfig config = f.config;
  applyOptions(config, options, kExportScope, "rotpatch.export");
  check(exporters::validateExportOptions(config.exportOptions));
  Result<exporters::ExportReport> r = Status::internal("not run");
  check(withoutGil([&]() -> Status {
    // The section refused (or, when none was given, chosen) before anything is written; the
    // export chooses it again the same way.
    exporters::ExportOptions probe = config.exportOptions;
    ROTPATCH_RETURN_IF_ERROR(exporters::chooseSection(*f.model, probe));
    ROTPATCH_RETURN_IF_ERROR(makeDirectories(dir));
    ROTPATCH_RETURN_IF_ERROR(fabrication::writeFabrication(dir, *f.model));
    r = exporters::exportFabrication(*f.model, dir, config.exportOptions);
    return Status::ok();
  }));
  const exporters::ExportReport rep = unwrap(std::move(r));
  py::dict d;
  d["files"] = rep.files;
  d["totals"] = totalsOf(rep.totals);
  d["sheets"] = rep.totals.sheets;
  d["sheet_yield"] = rep.totals.sheetYield;
  d["unplaced_parts"] = rep.totals.unplacedParts;
  d["step_prototypes"] = rep.stepPrototypes;
  d["step_instances"] = rep.stepInstances;
  d["failed_parts"] = rep.checks.failedParts();
  d["clashes"] = rep.checks.clashes.size();
  return d;
}

py::list optionsTable() {
  const cli::RunConfig defaults;
  py::list l;
  for (const auto& o : cli::configOptions()) {
    py::dict d;
    d["key"] = o.key;
    d["flag"] = o.flag;
    d["name"] = o.flag.empty() ? py::object(py::none()) : py::object(py::str(flagName(o)));
    d["default"] = toPython(o.get(defaults));
    d["section"] = o.section;
    d["help"] = o.help;
    l.append(d);
  }
  return l;
}

py::object newException(const char* name, PyObject* bases, const char* doc) {
  PyObject* e = PyErr_NewExceptionWithDoc(name, doc, bases, nullptr);
  if (!e) throw py::error_already_set();
  return py::reinterpret_steal<py::object>(e);
}

}  // namespace

}  // namespace rotpatch::python

PYBIND11_MODULE(_rotpatch, m) {
  using namespace rotpatch::python;
  m.doc() = "rotpatch: free-form surfaces approximated by rotational patches (C++ core)";
  m.attr("__version__") = rotpatch::kVersion;
  // The classes live as long as the process (the pointers are kept for raise()).
  py::object error = newException("rotpatch.Error", PyExc_RuntimeError,
                                  "The method failed (the CLI exits 1 on these).");
  py::object bases = py::make_tuple(error, py::handle(PyExc_ValueError));
  py::object inputError = newException("rotpatch.InputError", bases.ptr(),
                                       "Bad input or options (the CLI exits 2 on these).");
  gError = error.inc_ref().ptr();
  gInputError = inputError.inc_ref().ptr();
  m.attr("Error") = error;
  m.attr("InputError") = inputError;

  py::class_<RunResult>(m, "RunResult")
      .def_property_readonly("vertices", [](const RunResult& r) { return verticesOf(r.quadMesh.mesh); })
      .def_property_readonly("faces", [](const RunResult& r) { return facesOf(r.quadMesh.mesh); })
      .def_property_readonly("rows", [](const RunResult& r) { return rowsOf(r.quadMesh); })
      .def_property_readonly("patches", [](const RunResult& r) {
        return toPython(r.patches.contains("patches") ? r.patches["patches"] : r.patches);
      })
      .def_property_readonly("report", [](const RunResult& r) { return toPython(r.report); })
      .def_property_readonly("config", [](const RunResult& r) { return toPython(r.config); })
      .def_readonly("name", &RunResult::name)
      .def_readonly("converged", &RunResult::converged)
      .def_readonly("tolerance_met", &RunResult::toleranceMet)
      .def_readonly("warnings", &RunResult::warnings)
      .def("__repr__", [](const RunResult& r) {
        const json& s = r.report;
        std::ostringstream o;
        o << "<rotpatch.RunResult " << r.name << ": n_p " << s.value("n_p", 0) << ", n_f "
          << s.value("n_f", 0) << ", k_f " << s.value("k_f", 0) << ", n_t " << s.value("n_t", 0)
          << ">";
        return o.str();
      });
  py::class_<Fabrication>(m, "Fabrication")
      .def_property_readonly("classes", &classesOf)
      .def_property_readonly("parts", &partsOf)
      .def_property_readonly("totals", [](const Fabrication& f) { return totalsOf(f); })
      .def_property_readonly("units", [](const Fabrication& f) { return f.model->units; })
      .def_property_readonly("input_unit_mm", [](const Fabrication& f) { return f.model->inputUnitMm; })
      .def_property_readonly("scale", [](const Fabrication& f) { return f.model->scale; })
      .def("__repr__", [](const Fabrication& f) {
        std::ostringstream o;
        o << "<rotpatch.Fabrication: " << f.model->parts.size() << " parts in "
          << f.model->classes.size() << " classes>";
        return o.str();
      });

  m.def("run", &run, py::arg("V"), py::arg("F"), py::arg("tolerance") = py::none(),
        py::arg("options") = py::dict(), py::arg("progress") = py::none(),
        py::arg("name") = "mesh");
  m.def("fit", &fit, py::arg("V"), py::arg("F"), py::arg("corners") = py::none(),
        py::arg("name") = "mesh");
  m.def("fabricate", &fabricate, py::arg("source"), py::arg("options") = py::dict(),
        py::arg("name") = "mesh");
  m.def("verify", &verify, py::arg("source"));
  m.def("export", &exportFabrication, py::arg("fabrication"), py::arg("dir"),
        py::arg("options") = py::dict());
  m.def("options", &optionsTable);
}
