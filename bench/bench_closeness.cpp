// Benchmark of closeness and repetition (issue 18): the default run of `rotpatch run` (the
// tolerance search at 1% of the bounding-box diagonal, both ways) on the bench's free-form set
// (the generated roof, dome, saddle and twisted tower, and every mesh of ../shared/data/meshes)
// at ~3,500 faces, as one table with the medians, then the frontier: r at tolerances of 2%, 1%
// and 0.5% for each input. One run each (the counts and distances are deterministic; the times
// are wall clock on a shared machine).
//
//   bench_closeness [--only NAME] [--tolerance F] [--no-frontier] [--no-pb]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "examples/generators/surfaces.h"
#include "bench/bench_inputs.h"
#include "geometry/input/input_surface.h"
#include "geometry/pipeline/pipeline.h"

using namespace rotpatch;
using namespace rotpatch::geometry;

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

using bench::Input;
using bench::sharedMeshes;

struct Outcome {
  bool ok = false;
  std::string failure;
  RunStatistics stats;
  double seconds = 0.0;
};

Outcome runAt(const InputSurface& in, double tolerance, bool pb) {
  PipelineOptions o;
  o.tolerance = tolerance;  // what `rotpatch run` does by default at 1%, keeping the boundary
  o.preserveBoundary = pb;
  const auto t0 = std::chrono::steady_clock::now();
  auto res = runPipeline(in, o);
  Outcome out;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!res) {
    out.failure = res.status().message();
    return out;
  }
  out.ok = true;
  out.stats = res->stats;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string only;
  double tolerance = 0.01;
  bool frontier = true, pb = true;  // the CLI default keeps the boundary
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--only") && i + 1 < argc) only = argv[++i];
    else if (!std::strcmp(argv[i], "--tolerance") && i + 1 < argc) tolerance = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--no-frontier")) frontier = false;
    else if (!std::strcmp(argv[i], "--no-pb")) pb = false;
  }
  std::vector<Input> inputs;
  for (const char* name : {"roof", "dome", "saddle", "tower"}) {
    PolygonSoup soup;
    examples::makeExample(name, 8000, 1, soup);
    inputs.push_back({name, makeInputSurface(soup, name)});
  }
  const std::string shared = sharedMeshes();
  if (!shared.empty()) {
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(shared)) {
      const std::string ext = e.path().extension().string();
      if (ext == ".obj" || ext == ".ply" || ext == ".off" || ext == ".stl") files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files)
      inputs.push_back({std::filesystem::path(f).stem().string(), loadInputSurface(f)});
  }
  std::printf("bench_closeness: the default run (tolerance search, %.3g%% of the diagonal both ways%s), "
              "~3,500 faces, one run each\n", tolerance * 100, pb ? ", boundary kept" : ", --no-preserve-boundary");
  std::printf("%-36s %4s %5s %6s %6s %6s %9s %9s %9s %7s %4s %3s %7s\n", "input", "n_p", "n_f", "n_t/n_f",
              "r", "eps_s", "hausdorff", "mesh->in", "in->mesh", "dihed", "met", "att", "t (s)");
  std::vector<double> rs, transitions, times;
  int met = 0, below = 0, runs = 0;
  std::vector<const Input*> done;
  for (const Input& in : inputs) {
    if (!only.empty() && in.name.find(only) == std::string::npos) continue;
    if (!in.surface) {
      std::printf("%-36s input rejected: %s\n", in.name.c_str(), in.surface.status().message().c_str());
      continue;
    }
    const Outcome o = runAt(in.surface.value(), tolerance, pb);
    ++runs;
    if (!o.ok) {
      std::printf("%-36s failed: %s\n", in.name.c_str(), o.failure.c_str());
      std::fflush(stdout);
      continue;
    }
    const RunStatistics& st = o.stats;
    const double nt = st.nf > 0 ? static_cast<double>(st.nt) / st.nf : 0.0;
    std::printf("%-36s %4d %5d %6.1f%% %6.3f %6.1e %8.3f%% %8.3f%% %8.3f%% %7.1f %4s %3zu %7.1f\n",
                in.name.c_str(), st.np, st.nf, 100 * nt, st.r, st.epsS, 100 * st.deviation.hausdorff(),
                100 * st.deviation.meshToInput.max, 100 * st.deviation.inputToMesh.max, st.maxDihedralDeg,
                st.toleranceMet ? "yes" : "NO", st.toleranceSearch.size(), o.seconds);
    std::fflush(stdout);
    rs.push_back(st.r);
    transitions.push_back(nt);
    times.push_back(o.seconds);
    met += st.toleranceMet;
    below += st.r < 0.35;
    done.push_back(&in);
  }
  std::printf("summary: %d inputs, %d within the tolerance; median r %.3f (target >= 0.55), %d below "
              "0.35 (target 0); median n_t/n_f %.1f%% (target <= 40%%); median time %.1f s, largest %.1f s\n",
              runs, met, median(rs), below, 100 * median(transitions), median(times),
              times.empty() ? 0.0 : *std::max_element(times.begin(), times.end()));
  if (!frontier) return 0;
  std::printf("\nbench_closeness: the frontier, r (and n_p) of the result kept at each tolerance\n");
  std::printf("%-36s %16s %16s %16s\n", "input", "2%", "1%", "0.5%");
  for (const Input* in : done) {
    std::printf("%-36s", in->name.c_str());
    for (double t : {0.02, 0.01, 0.005}) {
      const Outcome o = runAt(in->surface.value(), t, pb);
      if (!o.ok) std::printf(" %16s", "failed");
      else
        std::printf(" %8.3f (%3d)%s", o.stats.r, o.stats.np, o.stats.toleranceMet ? "  " : " *");
    }
    std::printf("\n");
    std::fflush(stdout);
  }
  std::printf("(*: not met; the closest attempt)\n");
  return 0;
}
