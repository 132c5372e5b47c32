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
#include "examples/generators/surfaces.h"
#include "geometry/input_surface.h"
#include "geometry/pipeline.h"

using namespace rotpatch;

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Input {
  std::string name;
  Result<InputSurface> surface;
};

std::string sharedMeshes() {
  for (const char* d : {"../shared/data/meshes", "../../shared/data/meshes", "../../../shared/data/meshes"})
    if (std::filesystem::is_directory(d)) return d;
  return "";
}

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
  return 0;
}
