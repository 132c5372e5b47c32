// Benchmark of the whole run (issue 4, item 9): `rotpatch run` without the file output, on the
// generated surfaces and on ../shared/data/meshes, with per-stage times, Table 1's counts, the
// reduction r and the deviations, as one table. Wall-clock medians of several runs (the machine
// is shared); the counts and deviations are deterministic.
//
//   bench_run [--runs N] [--only NAME] [--edge-length L]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "examples/generators/c1_sweep.h"
#include "examples/generators/grid_layout.h"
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
  return v[v.size() / 2];
}

using bench::Input;
using bench::sharedMeshes;

}  // namespace

int main(int argc, char** argv) {
  int runs = 3;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) only = argv[++i];
  }
  std::vector<Input> inputs;
  for (const char* name : {"roof", "dome", "saddle", "tower", "canopy", "ring"}) {
    PolygonSoup soup;
    examples::makeExample(name, 8000, 1, soup);
    inputs.push_back({name, makeInputSurface(soup, name)});
  }
  {
    PolygonSoup soup = examples::c1SaddleRing().sample(8000, 1);
    inputs.push_back({"saddle-ring", makeInputSurface(soup, "saddle-ring")});
  }
  const std::string shared = sharedMeshes();
  if (!shared.empty()) {
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(shared)) {
      std::string ext = e.path().extension().string();
      if (ext == ".obj" || ext == ".ply" || ext == ".off" || ext == ".stl") files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) inputs.push_back({std::filesystem::path(f).stem().string(), loadInputSurface(f)});
  }
  std::printf("bench_run: whole run (remeshing, segmentation, optimisation, tessellation, "
              "post-processing, statistics), default options, median of %d runs (wall clock)\n", runs);
  std::printf("%-34s %6s %4s %6s %5s %5s %6s %9s %9s %7s %8s  stages (s)\n", "input", "tris", "n_p",
              "n_f", "k_f", "n_t", "r", "rms/diag", "max/diag", "kink", "t (s)");
  for (const Input& in : inputs) {
    if (!only.empty() && in.name.find(only) == std::string::npos) continue;
    if (!in.surface) {
      std::printf("%-34s input rejected: %s\n", in.name.c_str(), in.surface.status().message().c_str());
      continue;
    }
    std::vector<double> total;
    std::map<std::string, std::vector<double>> stage;
    std::vector<std::string> order;
    RunStatistics last;
    std::string failure;
    for (int r = 0; r < runs; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      auto res = runPipeline(in.surface.value(), PipelineOptions{});
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!res) {
        failure = res.status().message();
        break;
      }
      total.push_back(t);
      last = res->stats;
      for (const auto& [n, s] : last.stages) {
        if (!stage.count(n)) order.push_back(n);
        stage[n].push_back(s);
      }
    }
    if (!failure.empty()) {
      std::printf("%-34s %6zu failed: %s\n", in.name.c_str(), in.surface->mesh.n_faces(), failure.c_str());
      std::fflush(stdout);
      continue;
    }
    std::string stages;
    char buf[64];
    for (const auto& n : order) {
      std::snprintf(buf, sizeof buf, "%s%s %.2f", stages.empty() ? "" : ", ", n.c_str(), median(stage[n]));
      stages += buf;
    }
    std::printf("%-34s %6zu %4d %6d %5d %5d %6.3f %9.2e %9.2e %7.2f %8.2f  %s\n", in.name.c_str(),
                in.surface->mesh.n_faces(), last.np, last.nf, last.kf, last.nt, last.r,
                last.rmsDeviation, last.maxDeviation, last.maxKinkDeg, median(total), stages.c_str());
    std::fflush(stdout);
  }
  // The same stages after the segmentation, from a layout built by construction (3 x 2 patches
  // on grid lines, each replaced by its delta_b fit): what the optimisation, tessellation and
  // post-processing reach when the layout is a good one.
  std::printf("\nbench_run: from a 3 x 2 grid layout (no segmentation), default options, median of %d runs\n", runs);
  std::printf("%-34s %6s %4s %6s %5s %5s %6s %9s %9s %7s %8s\n", "input", "tris", "n_p", "n_f", "k_f", "n_t",
              "r", "rms/diag", "max/diag", "kink", "t (s)");
  const std::vector<std::pair<std::string, examples::SurfaceFn>> freeForms = {
      {"roof (grid layout)", examples::waveRoof()},
      {"dome (grid layout)", examples::skewedDome()},
      {"saddle (grid layout)", examples::saddle()}};
  for (const auto& [name, f] : freeForms) {
    if (!only.empty() && name.find(only) == std::string::npos) continue;
    examples::GridLayoutSpec spec;
    spec.nu = 72;
    spec.nv = 54;
    spec.uSplits = {24, 48};
    spec.vSplits = {27};
    auto c = examples::makeGridLayoutCase(f, spec);
    if (!c) {
      std::printf("%-34s failed: %s\n", name.c_str(), c.status().message().c_str());
      continue;
    }
    std::vector<double> total;
    RunStatistics last;
    for (int r = 0; r < runs; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      auto res = runFromLayout(c->input, c->layout, PipelineOptions{});
      total.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      if (!res) {
        std::printf("%-34s failed: %s\n", name.c_str(), res.status().message().c_str());
        break;
      }
      last = res->stats;
    }
    std::printf("%-34s %6zu %4d %6d %5d %5d %6.3f %9.2e %9.2e %7.2f %8.2f\n", name.c_str(),
                c->input.mesh.n_faces(), last.np, last.nf, last.kf, last.nt, last.r, last.rmsDeviation,
                last.maxDeviation, last.maxKinkDeg, median(total));
    std::fflush(stdout);
  }
  // Issue 4, deliverable 9 asks for r >= 0.5 with the largest deviation under 1% of the diagonal
  // on the generated free-form surfaces: how r and the deviations trade off against eps_s (the
  // default 0.0025 first), with and without boundary preservation (Section 4.1), one run each.
  std::printf("\nbench_run: the free-form surfaces against eps_s (delta_b threshold of the "
              "segmentation), with --preserve-boundary (pb) or not, other options default, one "
              "run each\n");
  std::printf("%-34s %9s %4s %6s %5s %5s %6s %9s %9s %7s %8s\n", "input", "eps_s", "n_p", "n_f", "k_f",
              "n_t", "r", "rms/diag", "max/diag", "kink", "t (s)");
  for (const Input& in : inputs) {
    if (in.name != "roof" && in.name != "dome" && in.name != "saddle") continue;
    if (!only.empty() && in.name.find(only) == std::string::npos) continue;
    if (!in.surface) continue;
    for (auto [eps, keepBoundary] : std::vector<std::pair<double, bool>>{
             {0.0025, false}, {1e-4, false}, {1e-4, true}, {5e-5, false}, {5e-5, true},
             {2e-5, false}, {2e-5, true}, {1.5e-5, true}}) {
      PipelineOptions o;
      o.segmentation.epsS = eps;
      o.preserveBoundary = keepBoundary;
      const std::string name = in.name + (keepBoundary ? " pb" : "");
      const auto t0 = std::chrono::steady_clock::now();
      auto res = runPipeline(in.surface.value(), o);
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!res) {
        std::printf("%-34s %9.1e failed: %s\n", name.c_str(), eps, res.status().message().c_str());
        continue;
      }
      const RunStatistics& st = res->stats;
      std::printf("%-34s %9.1e %4d %6d %5d %5d %6.3f %9.2e %9.2e %7.2f %8.2f\n", name.c_str(), eps,
                  st.np, st.nf, st.kf, st.nt, st.r, st.rmsDeviation, st.maxDeviation, st.maxKinkDeg, t);
      std::fflush(stdout);
    }
  }
  // The tolerance search over the bench set: bench_closeness.
  return 0;
}
