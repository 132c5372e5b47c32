// Scaling benchmark (issue 19, deliverable 6): how the run's cost grows with the output faces and
// with the input triangles, as tables from which the growth exponent can be read.
//
// 1. Output faces: the wave roof (`rotpatch example roof`, 8,000 triangles) at eps_s 1e-4 (six
//    patches) and target_faces 3,500 / 14,000 / 56,000: per stage the median wall-clock time
//    and the peak resident memory while it ran, "after segmentation" (replacement, optimisation,
//    tessellation, post-processing, statistics) summed, and the exponent
//    log(t2 / t1) / log(n2 / n1) against the row above. Then the post-processing alone, repeated
//    on the run's own tessellation.
// 2. Input triangles: the same roof sampled at 7,000 to 1.1 million triangles, written as OBJ,
//    read back (readPolygonSoup, MB/s), made an input surface (repair, normalisation, the
//    OpenMesh mesh), and remeshed to the run's density (remesh with the pipeline's options).
//
//   bench_scaling [--runs N] [--faces N,N,...] [--triangles N,N,...] [--eps-s E]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "examples/generators/surfaces.h"
#include "geometry/input/input_surface.h"
#include "geometry/input/mesh_io.h"
#include "geometry/input/remesh.h"
#include "geometry/model/closest_point.h"
#include "geometry/pipeline/pipeline.h"

using namespace rotpatch;
using namespace rotpatch::geometry;

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Peak resident memory (VmHWM, MB) since the last reset; the reset writes 5 to
// /proc/self/clear_refs (Linux), so that each stage's peak can be read on its own.
double peakMegabytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
  return 0.0;
}

void resetPeak() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
}

// Records the peak memory of each stage from the pipeline's progress reports: a report of a
// stage other than the current one closes the current one.
class StagePeaks : public Progress {
 public:
  void report(const std::string& stage, double) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stage == current_) return;
    close();
    current_ = stage;
  }
  bool cancelled() const override { return false; }
  std::map<std::string, double> finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    close();
    current_.clear();
    return std::move(peak_);
  }

 private:
  void close() {
    if (!current_.empty()) peak_[current_] = std::max(peak_[current_], peakMegabytes());
    resetPeak();
  }
  std::mutex mutex_;
  std::string current_;
  std::map<std::string, double> peak_;
};

std::vector<int> parseList(const char* s) {
  std::vector<int> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(std::atoi(item.c_str()));
  return out;
}

double exponent(double t1, double t0, double n1, double n0) {
  if (!(t0 > 0) || !(t1 > 0) || n1 == n0) return 0.0;
  return std::log(t1 / t0) / std::log(n1 / n0);
}

const std::vector<std::string> kAfterSegmentation = {"replacement", "optimisation", "tessellation",
                                                     "post_processing", "statistics"};

void facesTable(const InputSurface& input, const std::vector<int>& faces, double epsS, int runs) {
  std::printf("bench_scaling: output faces, wave roof (%zu triangles), eps_s %.1e, median of %d "
              "runs; seconds, peak resident MB while the stage ran in [ ]\n",
              input.mesh.n_faces(), epsS, runs);
  std::printf("%7s %6s %5s %6s %14s %14s %14s %14s %14s %9s %7s %9s %7s %7s\n", "target", "n_f",
              "n_t", "rounds", "segmentation", "optimisation", "tessellation", "post_process",
              "statistics", "after seg", "exp", "post", "exp", "peak MB");
  double prevAfter = 0, prevPost = 0, prevN = 0;
  for (int target : faces) {
    PipelineOptions o;
    o.segmentation.epsS = epsS;
    o.targetFaces = target;
    std::map<std::string, std::vector<double>> t;
    std::map<std::string, double> peak;
    std::vector<double> after;
    RunStatistics last;
    double runPeak = 0;
    Result<PipelineResult> res = Status::internal("not run");
    for (int r = 0; r < runs; ++r) {
      StagePeaks peaks;
      o.progress = &peaks;
      resetPeak();
      res = runPipeline(input, o);
      for (const auto& [stage, mb] : peaks.finish()) peak[stage] = std::max(peak[stage], mb);
      runPeak = std::max(runPeak, peakMegabytes());
      if (!res) break;
      last = res->stats;
      double a = 0;
      for (const auto& [stage, s] : last.stages) {
        t[stage].push_back(s);
        if (std::find(kAfterSegmentation.begin(), kAfterSegmentation.end(), stage) !=
            kAfterSegmentation.end())
          a += s;
      }
      after.push_back(a);
    }
    if (!res) {
      std::printf("%7d failed: %s\n", target, res.status().message().c_str());
      continue;
    }
    auto cell = [&](const std::string& stage) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%6.2f [%4.0f]", median(t[stage]), peak[stage]);
      return std::string(buf);
    };
    for (const auto& [stage, mb] : peak) runPeak = std::max(runPeak, mb);
    const double n = last.nf, a = median(after), p = median(t["post_processing"]);
    std::printf("%7d %6d %5d %6d %14s %14s %14s %14s %14s %9.2f %7.2f %9.2f %7.2f %7.0f\n", target,
                last.nf, last.nt, last.transitionRounds, cell("segmentation").c_str(),
                cell("optimisation").c_str(), cell("tessellation").c_str(),
                cell("post_processing").c_str(), cell("statistics").c_str(), a,
                exponent(a, prevAfter, n, prevN), p, exponent(p, prevPost, n, prevN), runPeak);
    std::fflush(stdout);
    prevAfter = a;
    prevPost = p;
    prevN = n;
  }
  std::printf("  exp: log(t / t_prev) / log(n_f / n_f_prev), the growth exponent (1: linear); "
              "after seg: replacement + optimisation + tessellation + post-processing + "
              "statistics (both row alignments post-processed, in parallel)\n\n");
}

// The post-processing alone on the tessellation of one run, repeated.
void postProcessTable(const InputSurface& input, const std::vector<int>& faces, double epsS,
                      int runs) {
  std::printf("bench_scaling: post-processing alone (postProcess on the run's kept "
              "tessellation, default options), median of %d runs\n", runs);
  std::printf("%7s %6s %6s %6s %9s %7s\n", "target", "n_f", "n_t", "rounds", "t (s)", "exp");
  double prevT = 0, prevN = 0;
  const TriangleSet set(input.mesh);
  for (int target : faces) {
    PipelineOptions o;
    o.segmentation.epsS = epsS;
    o.targetFaces = target;
    auto res = runPipeline(input, o);
    if (!res) continue;
    PostProcessOptions po = o.post;
    po.closest = [&set](const Vec3& x) { return set.closest(x).point; };
    std::vector<double> t;
    QuadMesh qm;
    for (int r = 0; r < runs; ++r) {
      const auto t0 = Clock::now();
      auto q = postProcess(res->assembly, res->counts, res->grids, po);
      t.push_back(seconds(t0));
      if (q) qm = std::move(q.value());
    }
    const double n = qm.numFaces(), m = median(t);
    std::printf("%7d %6d %6d %6d %9.3f %7.2f\n", target, qm.numFaces(), qm.numTransitionFaces(),
                qm.iterations, m, exponent(m, prevT, n, prevN));
    std::fflush(stdout);
    prevT = m;
    prevN = n;
  }
  std::printf("\n");
}

void trianglesTable(const std::vector<int>& triangles, int runs) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("bench_scaling_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::printf("bench_scaling: input triangles, wave roof; read (readPolygonSoup), input "
              "(repair, normalisation, mesh) and remesh (default options) in seconds, median of "
              "%d runs; peak resident MB of input + remesh\n", runs);
  std::printf("%9s %4s %8s %8s %8s %8s %7s %8s %7s %8s %7s %7s\n", "triangles", "fmt", "MB",
              "read", "MB/s", "input", "exp", "remesh", "exp", "out tris", "hd/diag", "peak MB");
  std::map<std::string, std::pair<double, double>> prev;  // format: (n, read + input)
  double prevRemesh = 0, prevN = 0;
  for (int n : triangles) {
    PolygonSoup soup;
    examples::makeExample("roof", n, 1, soup);
    const double tris = static_cast<double>(soup.faces.size());
    const std::string obj = (dir / "roof.obj").string();
    if (!writeObj(obj, soup)) continue;
    const double mb = std::filesystem::file_size(obj) / 1e6;
    std::vector<double> read, input, rem;
    RemeshReport report;
    double peak = 0;
    for (int r = 0; r < runs; ++r) {
      auto t0 = Clock::now();
      auto s = readPolygonSoup(obj);
      read.push_back(seconds(t0));
      if (!s) {
        std::printf("%9d read failed: %s\n", n, s.status().message().c_str());
        break;
      }
      resetPeak();
      t0 = Clock::now();
      auto in = makeInputSurface(std::move(s.value()), obj);
      input.push_back(seconds(t0));
      if (!in) break;
      TriMesh mesh = in->mesh;
      t0 = Clock::now();
      PipelineOptions o;
      if (!remesh(mesh, o.remeshing, &report)) break;
      rem.push_back(seconds(t0));
      peak = std::max(peak, peakMegabytes());
    }
    const double ti = median(read) + median(input), tr = median(rem);
    auto& [pn, pt] = prev["obj"];
    std::printf("%9.0f %4s %8.1f %8.3f %8.1f %8.3f %7.2f %8.3f %7.2f %8d %7.1e %7.0f\n", tris,
                "obj", mb, median(read), mb / std::max(1e-9, median(read)), median(input),
                exponent(ti, pt, tris, pn), tr, exponent(tr, prevRemesh, tris, prevN),
                report.outputTriangles, report.hausdorff(), peak);
    pn = tris;
    pt = ti;
    prevRemesh = tr;
    prevN = tris;
    std::fflush(stdout);
  }
  std::filesystem::remove_all(dir);
  std::printf("  exp: of read + input, and of remesh, against the row above\n\n");
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 3;
  double epsS = 1e-4;
  std::vector<int> faces = {3500, 14000, 56000};
  std::vector<int> triangles = {7000, 70000, 280000, 1120000};
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--runs") && i + 1 < argc)
      runs = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--faces") && i + 1 < argc)
      faces = parseList(argv[++i]);
    else if (!std::strcmp(argv[i], "--triangles") && i + 1 < argc)
      triangles = parseList(argv[++i]);
    else if (!std::strcmp(argv[i], "--eps-s") && i + 1 < argc)
      epsS = std::atof(argv[++i]);
  }
  PolygonSoup soup;
  examples::makeExample("roof", 8000, 1, soup);
  auto input = makeInputSurface(soup, "roof");
  if (!input) {
    std::printf("bench_scaling: %s\n", input.status().message().c_str());
    return 1;
  }
  if (!faces.empty()) {
    facesTable(input.value(), faces, epsS, runs);
    postProcessTable(input.value(), faces, epsS, runs);
  }
  if (!triangles.empty()) trianglesTable(triangles, runs);
  return 0;
}
