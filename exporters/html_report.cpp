#include "exporters/html_report.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "exporters/picture.h"
#include "geometry/core/atomic_file.h"
#include "geometry/core/json_format.h"
#include "geometry/input/mesh_io.h"

namespace rotpatch::exporters {

extern const char kThreeJs[];
extern const std::size_t kThreeJsSize;
extern const char kThreeLicense[];
extern const std::size_t kThreeLicenseSize;

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

Result<std::string> readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return Status::io(p.string() + ": cannot be opened for reading");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Result<json> readJson(const fs::path& p) {
  auto text = readFile(p);
  if (!text) return text.status();
  try {
    return json::parse(text.value());
  } catch (const json::exception& e) {
    return Status::invalidInput(p.string() + ": not valid JSON");
  }
}

std::string escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string num(const json& j, const char* f = "%.4g") {
  if (!j.is_number()) return j.is_null() ? "&ndash;" : escape(j.dump());
  char buf[64];
  std::snprintf(buf, sizeof buf, f, j.get<double>());
  return buf;
}

double srgbToLinear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

template <class T>
std::string bytesOf(const std::vector<T>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

// The final mesh for the viewer: a non-indexed triangle soup (two triangles per quad) with one
// colour per face (linear RGB bytes, as three.js expects vertex colours), the quad edges as line
// segments, and the view of the pictures.
Result<json> viewerData(const fs::path& dir) {
  auto soup = geometry::readPolygonSoup((dir / "quadmesh.obj").string());
  if (!soup) return soup.status();
  const geometry::PolygonSoup& q = soup.value();
  // Rows (patch, row) in numeric order, as the pictures colour them; transition faces white.
  std::map<std::pair<int, int>, int> rows;
  std::vector<std::pair<int, int>> faceRow(q.faces.size(), {-1, -1});
  for (size_t f = 0; f < q.faces.size(); ++f) {
    int p, r;
    if (std::sscanf(q.groupOf(f).c_str(), "row_%d_%d", &p, &r) == 2) {
      faceRow[f] = {p, r};
      rows.emplace(faceRow[f], 0);
    }
  }
  int k = 0;
  for (auto& e : rows) e.second = k++;
  const std::vector<Rgb> palette = categoryColours(std::max(1, k));
  Eigen::AlignedBox3d box;
  for (const auto& p : q.points) box.extend(p);
  const Vec3 c = box.center();
  std::vector<float> pos, edges;
  std::vector<unsigned char> col;
  std::set<std::pair<int, int>> seen;
  for (size_t f = 0; f < q.faces.size(); ++f) {
    const auto& face = q.faces[f];
    const Rgb rgb = faceRow[f].first >= 0 ? palette[rows.at(faceRow[f])] : Rgb{1.0, 1.0, 1.0};
    for (size_t t = 1; t + 1 < face.size(); ++t)
      for (int v : {face[0], face[t], face[t + 1]}) {
        for (int a = 0; a < 3; ++a) pos.push_back(static_cast<float>(q.points[v][a] - c[a]));
        for (int a = 0; a < 3; ++a)
          col.push_back(static_cast<unsigned char>(std::lround(255 * srgbToLinear(rgb[a]))));
      }
    for (size_t i = 0; i < face.size(); ++i) {
      int a = face[i], b = face[(i + 1) % face.size()];
      if (!seen.insert({std::min(a, b), std::max(a, b)}).second) continue;
      for (int v : {a, b})
        for (int d = 0; d < 3; ++d) edges.push_back(static_cast<float>(q.points[v][d] - c[d]));
    }
  }
  const Camera cam = fitCamera(q);
  json j;
  j["positions"] = base64(bytesOf(pos));
  j["colors"] = base64(bytesOf(col));
  j["edges"] = base64(bytesOf(edges));
  j["radius"] = 0.5 * box.diagonal().norm();
  j["view"] = {cam.viewDirection.x(), cam.viewDirection.y(), cam.viewDirection.z()};
  j["up"] = {cam.up.x(), cam.up.y(), cam.up.z()};
  j["faces"] = q.faces.size();
  j["rows"] = k;
  return j;
}

// Errors of the page (uncaught exceptions, console.error, e.g. a shader that does not compile)
// are counted on <body data-errors> and shown under the 3D view, so that a reader sees why the
// view is missing and a test can read them from the DOM.
const char* kErrorCollector = R"js(<script>
(function () {
  const note = (text) => {
    document.body.dataset.errors = String(Number(document.body.dataset.errors || 0) + 1);
    const p = document.getElementById('view-status');
    if (p) p.textContent = 'The 3D view could not be shown: ' + text;
  };
  window.addEventListener('error', (e) => note(e.message || String(e)));
  window.addEventListener('unhandledrejection', (e) => note(String(e.reason)));
  const original = console.error;
  console.error = function (...args) { note(args.map(String).join(' ')); original.apply(console, args); };
})();
</script>
)js";

const char* kStyle = R"css(
body { font-family: system-ui, -apple-system, "Segoe UI", Helvetica, Arial, sans-serif;
       margin: 2em auto; max-width: 1040px; color: #1d1d1f; line-height: 1.45; padding: 0 1em; }
h1 { font-size: 1.7em; margin-bottom: 0.2em; }
h2 { font-size: 1.25em; margin-top: 2em; border-bottom: 1px solid #ddd; padding-bottom: 0.2em; }
.sub { color: #555; margin-top: 0; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.92em; }
th, td { border: 1px solid #d8d8d8; padding: 0.25em 0.6em; text-align: right; }
th { background: #f2f2f2; }
td.l, th.l { text-align: left; }
.bar { display: inline-block; height: 0.8em; background: #4a7fb5; vertical-align: middle; }
figure { margin: 1em 0; }
figure img { max-width: 100%; border: 1px solid #e2e2e2; }
figcaption { color: #555; font-size: 0.9em; }
#view3d { border: 1px solid #ccc; display: block; max-width: 100%; cursor: grab; background: #f4f4f4; }
details summary { cursor: pointer; }
.note { color: #666; font-size: 0.85em; }
)css";

// The viewer, run after three.js in the same module script: its own orbit control (drag to
// turn, wheel to zoom, double click to reset), rendering on demand.
const char* kViewer = R"js(
{
  const data = JSON.parse(document.getElementById('rotpatch-mesh').textContent);
  const decode = (s, T) => {
    const bin = atob(s);
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    return new T(bytes.buffer);
  };
  const canvas = document.getElementById('view3d');
  const renderer = new WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(canvas.clientWidth, canvas.clientHeight, false);
  renderer.setClearColor(0xf4f4f4, 1);
  const scene = new Scene();
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(decode(data.positions, Float32Array), 3));
  geometry.setAttribute('color', new BufferAttribute(decode(data.colors, Uint8Array), 3, true));
  geometry.computeVertexNormals();
  const material = new MeshLambertMaterial({ vertexColors: true, side: DoubleSide,
                                             polygonOffset: true, polygonOffsetFactor: 1,
                                             polygonOffsetUnits: 1 });
  scene.add(new Mesh(geometry, material));
  const edgeGeometry = new BufferGeometry();
  edgeGeometry.setAttribute('position', new BufferAttribute(decode(data.edges, Float32Array), 3));
  scene.add(new LineSegments(edgeGeometry,
                             new LineBasicMaterial({ color: 0x222222, transparent: true, opacity: 0.35 })));
  scene.add(new HemisphereLight(0xffffff, 0x666666, 1.6));
  const camera = new PerspectiveCamera(35, canvas.clientWidth / canvas.clientHeight,
                                       data.radius / 100, data.radius * 100);
  const sun = new DirectionalLight(0xffffff, 1.4);
  sun.position.set(-0.4, 0.8, 1.0);
  camera.add(sun);
  scene.add(camera);
  const up = new Vector3(...data.up).normalize();
  const home = new Vector3(...data.view).normalize().negate();
  const distance0 = data.radius / Math.sin((camera.fov / 2) * Math.PI / 180) * 0.85;
  let dir = home.clone(), distance = distance0;
  const render = () => {
    camera.position.copy(dir).multiplyScalar(distance);
    camera.up.copy(up);
    camera.lookAt(0, 0, 0);
    renderer.render(scene, camera);
  };
  let drag = null;
  canvas.addEventListener('pointerdown', (e) => { drag = { x: e.clientX, y: e.clientY };
                                                  canvas.setPointerCapture(e.pointerId); });
  canvas.addEventListener('pointerup', () => { drag = null; });
  canvas.addEventListener('pointermove', (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag = { x: e.clientX, y: e.clientY };
    const yaw = new Quaternion().setFromAxisAngle(up, -dx * 0.008);
    const right = new Vector3().crossVectors(up, dir).normalize();
    const pitch = new Quaternion().setFromAxisAngle(right, dy * 0.008);
    const next = dir.clone().applyQuaternion(pitch);
    if (Math.abs(next.dot(up)) < 0.995) dir = next;
    dir.applyQuaternion(yaw).normalize();
    render();
  });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    distance = Math.min(distance0 * 20, Math.max(distance0 / 20, distance * Math.exp(e.deltaY * 0.001)));
    render();
  }, { passive: false });
  canvas.addEventListener('dblclick', () => { dir = home.clone(); distance = distance0; render(); });
  render();
  document.body.dataset.rendered = 'yes';
  if (document.body.dataset.errors === '0')
    document.getElementById('view-status').textContent =
        data.faces + ' faces, ' + data.rows + ' classes of congruent faces.';
}
)js";

std::string statsSection(const json& rep) {
  std::ostringstream h;
  h << "<h2>Result (the paper's Table 1)</h2>\n<table>\n<tr>";
  for (const char* k : {"n_p", "n_f", "k_f", "n_t", "r", "E_c", "E_g", "E_n", "t (s)"})
    h << "<th>" << k << "</th>";
  h << "</tr>\n<tr><td>" << num(rep.value("n_p", json()), "%.0f") << "</td><td>"
    << num(rep.value("n_f", json()), "%.0f") << "</td><td>" << num(rep.value("k_f", json()), "%.0f")
    << "</td><td>" << num(rep.value("n_t", json()), "%.0f") << "</td><td>"
    << num(rep.value("r", json()), "%.3f") << "</td><td>" << num(rep.value("E_c", json()))
    << "</td><td>" << num(rep.value("E_g", json())) << "</td><td>" << num(rep.value("E_n", json()))
    << "</td><td>" << num(rep.value("t_seconds", json()), "%.1f") << "</td></tr>\n</table>\n";
  h << "<p class=\"note\">n_p patches; n_f faces; k_f rows of congruent fixed faces (one shape each); "
       "n_t transition faces; r = 1 &minus; (k_f + n_t) / n_f, the reduction of distinct face "
       "shapes; E_c, E_g, E_n closeness, gap and normal energies (normalised units).</p>\n";
  const json dev = rep.value("deviation", json::object());
  const json units = dev.value("in_input_units", json::object());
  auto side = [&](const char* key, const char* label) {
    const json d = dev.value(key, json::object()), u = units.value(key, json::object());
    h << "<tr><td class=\"l\">" << label << "</td><td>" << num(d.value("rms", json())) << "</td><td>"
      << num(d.value("max", json())) << "</td><td>" << num(u.value("max", json())) << "</td></tr>\n";
  };
  h << "<table>\n<tr><th class=\"l\">distance from the input, both ways</th><th>RMS (of the "
       "diagonal)</th><th>largest (of the diagonal)</th><th>largest (input units)</th></tr>\n";
  if (dev.is_object() && dev.contains("mesh_to_input")) {
    side("mesh_to_input", "final mesh to input");
    side("input_to_mesh", "input to final mesh");
    h << "<tr><td class=\"l\">Hausdorff</td><td></td><td>" << num(dev.value("hausdorff", json()))
      << "</td><td>" << num(units.value("hausdorff", json())) << "</td></tr>\n";
  } else {
    h << "<tr><td class=\"l\">final mesh to input</td><td>" << num(rep.value("rms_deviation", json()))
      << "</td><td>" << num(rep.value("max_deviation", json())) << "</td><td></td></tr>\n";
  }
  h << "</table>\n";
  if (dev.is_object() && dev.value("tolerance", json()).is_number())
    h << "<p><b>Tolerance " << num(dev.value("tolerance", json())) << " of the diagonal ("
      << num(units.value("tolerance", json())) << " input units): "
      << (dev.value("met", false) ? "met" : "NOT met") << ".</b></p>\n";
  h << "<p>Largest kink across a former seam: " << num(rep.value("max_kink_deg", json()), "%.3g")
    << "&deg;; largest dihedral angle between neighbouring faces: "
    << num(rep.value("max_dihedral_deg", json()), "%.3g") << "&deg;.</p>\n";
  if (rep.contains("tolerance_search") && rep["tolerance_search"].is_array()) {
    h << "<h3>Tolerance search</h3>\n<table>\n<tr><th>eps_s</th><th>n_p</th><th>n_f</th>"
         "<th>r</th><th>Hausdorff</th><th>seconds</th><th class=\"l\"></th></tr>\n";
    for (const json& a : rep["tolerance_search"]) {
      const bool coarse = a.value("coarse", false);
      const bool kept = !coarse && a.value("eps_s", json()) == rep.value("eps_s", json());
      std::string note = kept ? "kept" : coarse ? "coarse step" : "";
      if (a.contains("failure")) note = "no layout: " + a.value("failure", std::string());
      h << "<tr><td>" << num(a.value("eps_s", json())) << "</td><td>"
        << num(a.value("n_p", json()), "%.0f") << "</td><td>" << num(a.value("n_f", json()), "%.0f")
        << "</td><td>" << num(a.value("r", json()), "%.3f") << "</td><td>"
        << num(a.value("hausdorff", json())) << "</td><td>" << num(a.value("t_seconds", json()), "%.1f")
        << "</td><td class=\"l\">" << escape(note) << "</td></tr>\n";
    }
    h << "</table>\n<p class=\"note\">The result kept has the largest r among the runs within the "
         "tolerance, or, if none is, the smallest Hausdorff distance.</p>\n";
  }
  return h.str();
}

std::string stagesSection(const json& rep) {
  if (!rep.contains("stages") || !rep["stages"].is_object()) return "";
  double longest = 0, total = 0;
  for (auto it = rep["stages"].begin(); it != rep["stages"].end(); ++it)
    if (it->is_number()) longest = std::max(longest, it->get<double>()), total += it->get<double>();
  std::ostringstream h;
  h << "<h2>Stage times</h2>\n<table>\n<tr><th class=\"l\">stage</th><th>seconds</th><th class=\"l\"></th></tr>\n";
  for (auto it = rep["stages"].begin(); it != rep["stages"].end(); ++it) {
    const double s = it->is_number() ? it->get<double>() : 0.0;
    const int w = longest > 0 ? static_cast<int>(std::lround(300 * s / longest)) : 0;
    h << "<tr><td class=\"l\">" << escape(it.key()) << "</td><td>" << num(*it, "%.2f")
      << "</td><td class=\"l\"><span class=\"bar\" style=\"width:" << w << "px\"></span></td></tr>\n";
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", total);
  h << "<tr><th class=\"l\">total</th><th>" << buf << "</th><th></th></tr>\n</table>\n";
  return h.str();
}

std::string picturesSection(const fs::path& dir) {
  struct Pic {
    const char* name;
    const char* caption;
  };
  const Pic pics[] = {
      {"layout", "The input surface with the patch layout (one colour per patch)."},
      {"patches", "The optimised rotational patches, each tessellated uniformly in (u, v)."},
      {"quadmesh", "The final mesh: one colour per row of congruent faces, transition faces white "
                   "(as the paper's Figure 1)."},
      {"deviation", "Distance of the final mesh from the input, relative to the bounding-box diagonal."}};
  std::ostringstream h;
  bool any = false;
  for (const auto& p : pics) {
    const fs::path png = dir / "pictures" / (std::string(p.name) + ".png");
    auto bytes = readFile(png);
    if (!bytes) continue;
    if (!any) h << "<h2>Pictures</h2>\n";
    any = true;
    h << "<figure><img alt=\"" << p.name << "\" src=\"data:image/png;base64," << base64(bytes.value())
      << "\"><figcaption>" << p.caption << "</figcaption></figure>\n";
  }
  return h.str();
}

std::string scheduleSection(const fs::path& dir) {
  const fs::path fab = dir / "fab";
  auto sched = readJson(fab / "schedule.json");
  if (!sched) return "";
  const json& s = sched.value();
  std::ostringstream h;
  h << "<h2>Fabrication schedule</h2>\n";
  if (s.contains("totals")) {
    const json& t = s["totals"];
    h << "<table>\n<tr><th class=\"l\">item</th><th>classes</th><th>parts</th></tr>\n";
    for (const char* kind : {"panel", "node", "beam", "web"}) {
      const std::string c = std::string(kind) + "_classes", n = std::string(kind) + "s";
      if (!t.contains(c)) continue;
      h << "<tr><td class=\"l\">" << kind << "s</td><td>" << num(t[c], "%.0f") << "</td><td>"
        << num(t[n], "%.0f") << "</td></tr>\n";
    }
    h << "</table>\n<table>\n";
    for (const auto& [key, label, f] : std::vector<std::tuple<const char*, const char*, const char*>>{
             {"panel_area_m2", "panel area (m&sup2;)", "%.2f"},
             {"flat_area_m2", "flat (cut) area (m&sup2;)", "%.2f"},
             {"beam_length_m", "beam length (m)", "%.2f"},
             {"web_length_m", "web length (m)", "%.2f"},
             {"cut_length_m", "cut length (m)", "%.2f"},
             {"sheets", "sheets", "%.0f"},
             {"sheet_yield", "sheet yield", "%.3f"},
             {"max_development_error_mm", "largest development error (mm)", "%.3f"}})
      if (t.contains(key))
        h << "<tr><td class=\"l\">" << label << "</td><td>" << num(t[key], f) << "</td></tr>\n";
    h << "</table>\n";
  }
  if (s.contains("classes") && s["classes"].is_array() && !s["classes"].empty()) {
    h << "<details open><summary>Classes (" << s["classes"].size()
      << ")</summary>\n<table>\n<tr><th class=\"l\">class</th><th class=\"l\">kind</th><th>count</th>"
         "<th class=\"l\">material</th><th>quantity</th><th class=\"l\">unit</th><th>largest residual (mm)</th></tr>\n";
    for (const auto& c : s["classes"]) {
      h << "<tr><td class=\"l\">" << escape(c.value("id", "")) << "</td><td class=\"l\">"
        << escape(c.value("kind", "")) << "</td><td>" << num(c.value("count", json()), "%.0f")
        << "</td><td class=\"l\">" << escape(c.value("material", "")) << "</td><td>"
        << num(c.value("quantity", json()), "%.4g") << "</td><td class=\"l\">"
        << escape(c.value("quantity_unit", "")) << "</td><td>"
        << num(c.value("max_residual_mm", json()), "%.2g") << "</td></tr>\n";
    }
    h << "</table>\n</details>\n";
  }
  if (s.contains("sheets") && s["sheets"].is_array() && !s["sheets"].empty()) {
    h << "<h2>Cutting sheets</h2>\n<table>\n<tr><th class=\"l\">file</th><th>parts</th><th>yield</th></tr>\n";
    for (const auto& sh : s["sheets"])
      h << "<tr><td class=\"l\">" << escape(sh.value("file", "")) << "</td><td>"
        << num(sh.value("parts", json()), "%.0f") << "</td><td>" << num(sh.value("yield", json()), "%.3f")
        << "</td></tr>\n";
    h << "</table>\n";
  }
  // The sheet previews (SVG as data URIs, so that their ids do not collide in the page).
  std::vector<std::string> svgs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fab / "sheets", ec))
    if (e.path().extension() == ".svg") svgs.push_back(e.path().filename().string());
  std::sort(svgs.begin(), svgs.end());
  for (const auto& name : svgs) {
    auto bytes = readFile(fab / "sheets" / name);
    if (!bytes) continue;
    h << "<figure><img alt=\"" << escape(name) << "\" src=\"data:image/svg+xml;base64,"
      << base64(bytes.value()) << "\"><figcaption>" << escape(name)
      << " (red: cut, blue: engraved part ids, green: class labels)</figcaption></figure>\n";
  }
  return h.str();
}

std::string configSection(const fs::path& dir) {
  auto cfg = readJson(dir / "config.json");
  if (!cfg) return "";
  std::ostringstream h;
  h << "<h2>Configuration</h2>\n<p>The run repeats with <code>rotpatch run MESH --config "
       "config.json</code>.</p>\n<details><summary>Every option</summary>\n<table>\n"
       "<tr><th class=\"l\">option</th><th class=\"l\">value</th></tr>\n";
  std::function<void(const json&, const std::string&)> rows = [&](const json& j, const std::string& prefix) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
      if (key == "format" || key == "format_version") continue;  // the file's, not options
      if (it->is_object()) rows(*it, key);
      else h << "<tr><td class=\"l\"><code>" << escape(key) << "</code></td><td class=\"l\">"
             << escape(it->dump()) << "</td></tr>\n";
    }
  };
  rows(cfg.value(), "");
  h << "</table>\n</details>\n";
  return h.str();
}

}  // namespace

const char* threeJsVersion() { return ROTPATCH_THREE_VERSION; }

std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned n = (static_cast<unsigned char>(in[i]) << 16) |
                       (static_cast<unsigned char>(in[i + 1]) << 8) | static_cast<unsigned char>(in[i + 2]);
    out += t[(n >> 18) & 63];
    out += t[(n >> 12) & 63];
    out += t[(n >> 6) & 63];
    out += t[n & 63];
  }
  if (i < in.size()) {
    unsigned n = static_cast<unsigned char>(in[i]) << 16;
    if (i + 1 < in.size()) n |= static_cast<unsigned char>(in[i + 1]) << 8;
    out += t[(n >> 18) & 63];
    out += t[(n >> 12) & 63];
    out += i + 1 < in.size() ? t[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

Result<std::string> buildHtmlReport(const std::string& runDir, const HtmlReportOptions& options) {
  const fs::path dir(runDir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Status::io(runDir + ": not a directory");
  if (!fs::exists(dir / "report.json", ec))
    return Status::invalidInput(runDir + ": not a rotpatch run directory (no report.json)");
  auto rep = readJson(dir / "report.json");
  if (!rep) return rep.status();
  ROTPATCH_RETURN_IF_ERROR(checkFormat(rep.value(), "report", (dir / "report.json").string()));
  // The optional files are shown when readable, but one of a newer format is refused.
  for (const auto& [file, name] : {std::pair{"config.json", "config"},
                                   std::pair{"fab/schedule.json", "schedule"}})
    if (fs::exists(dir / file, ec))
      if (auto j = readJson(dir / file))
        ROTPATCH_RETURN_IF_ERROR(checkFormat(j.value(), name, (dir / file).string()));
  auto mesh = viewerData(dir);
  if (!mesh) return mesh.status();
  ROTPATCH_RETURN_IF_ERROR(checkCancelled(options.progress, "report"));
  std::string name = fs::absolute(dir, ec).filename().string();
  if (name.empty() || name == ".") name = runDir;
  json input;
  if (auto in = readJson(dir / "input.json")) input = in.value();

  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
    << "<title>rotpatch report: " << escape(name) << "</title>\n<style>" << kStyle << "</style>\n"
    << "</head>\n<body data-rendered=\"no\" data-errors=\"0\">\n" << kErrorCollector
    << "<h1>Rotational patches: " << escape(name) << "</h1>\n<p class=\"sub\">";
  if (input.is_object() && input.contains("file"))
    h << "Input <code>" << escape(input["file"].get<std::string>()) << "</code>";
  if (input.is_object() && input.contains("vertices"))
    h << " (" << num(input["vertices"], "%.0f") << " vertices, " << num(input["faces"], "%.0f") << " faces)";
  h << ". Free-form surface approximation using rotational patches (Liu, Xie, Lee, Wang, Pietroni, "
       "ACM TOG 2025): faces repeat exactly along each patch's arcs.</p>\n";
  h << "<h2>3D view</h2>\n<p>The final mesh, one colour per class of congruent faces (a row of a "
    << "patch; " << mesh.value()["rows"].get<int>() << " classes), transition faces white. Drag to "
    << "turn, scroll to zoom, double-click to reset.</p>\n<canvas id=\"view3d\" style=\"width:"
    << options.viewWidth << "px;height:" << options.viewHeight << "px\" width=\"" << options.viewWidth
    << "\" height=\"" << options.viewHeight << "\"></canvas>\n<p id=\"view-status\" class=\"note\">"
    << "The 3D view needs WebGL.</p>\n";
  h << statsSection(rep.value());
  h << picturesSection(dir);
  h << stagesSection(rep.value());
  h << scheduleSection(dir);
  h << configSection(dir);
  h << "<p class=\"note\">Written by rotpatch report. The 3D view uses three.js " << ROTPATCH_THREE_VERSION
    << " (MIT licence, reproduced in this page's source).</p>\n";
  h << "<script type=\"application/json\" id=\"rotpatch-mesh\">" << mesh.value().dump() << "</script>\n";
  h << "<script type=\"module\">\n/*\nthree.js " << ROTPATCH_THREE_VERSION << "\n"
    << std::string(kThreeLicense, kThreeLicenseSize) << "*/\n";
  std::string three(kThreeJs, kThreeJsSize);
  // A literal "</script" inside the code would end the element.
  for (size_t p = 0; (p = three.find("</script", p)) != std::string::npos; p += 2) three.replace(p, 2, "<\\/");
  h << three << "\n" << kViewer << "</script>\n</body>\n</html>\n";
  return h.str();
}

Status writeHtmlReport(const std::string& runDir, const HtmlReportOptions& options) {
  auto html = buildHtmlReport(runDir, options);
  if (!html) return html.status();
  ROTPATCH_RETURN_IF_ERROR(checkCancelled(options.progress, "report"));
  return writeFileAtomically((fs::path(runDir) / "report.html").string(), [&](std::ostream& out) {
    out << html.value();
    return static_cast<bool>(out);
  });
}

}  // namespace rotpatch::exporters
