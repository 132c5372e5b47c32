// Reader benchmark (issue 19, deliverable 2): readPolygonSoup on one generated file of each
// format (OBJ, PLY ASCII, PLY binary little and big endian, STL ASCII and binary) of about
// --mb megabytes (default 80) in the system temp directory: the median wall-clock time of
// --runs reads (default 5) and the throughput in MB/s (10^6 bytes of file per second). The mesh
// is a grid of random double coordinates (17 significant digits in the text formats, float in
// STL), two triangles per grid cell; OBJ faces alternate the forms `f a b c`, `f a/t b/t c/t`
// and `f a//n b//n c//n`, and the files are removed at the end.
//
//   bench_io [--mb N] [--runs N] [--only obj|ply|ply_le|ply_be|stl|stl_bin]

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "geometry/input/mesh_io.h"

using namespace rotpatch;
using namespace rotpatch::geometry;

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// A cols x rows grid of random points and its triangles.
struct Grid {
  int cols = 0, rows = 0;
  std::vector<double> xyz;
  std::vector<std::array<int, 3>> tris;
};

Grid makeGrid(int cols, int rows) {
  Grid g;
  g.cols = cols;
  g.rows = rows;
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  g.xyz.resize(3ull * cols * rows);
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      double* p = &g.xyz[3ull * (j * cols + i)];
      p[0] = i + 0.25 * u(rng);
      p[1] = j + 0.25 * u(rng);
      p[2] = u(rng);
    }
  for (int j = 0; j + 1 < rows; ++j)
    for (int i = 0; i + 1 < cols; ++i) {
      const int a = j * cols + i, b = a + 1, c = a + cols, d = c + 1;
      g.tris.push_back({a, b, d});
      g.tris.push_back({a, d, c});
    }
  return g;
}

void appendf(std::string& out, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
void appendf(std::string& out, const char* fmt, ...) {
  char buf[256];
  va_list ap;
  va_start(ap, fmt);
  const int n = std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  out.append(buf, static_cast<size_t>(n));
}

template <class T>
void appendBinary(std::string& out, T v, bool big) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big) std::reverse(b, b + sizeof(T));
  out.append(b, sizeof(T));
}

std::string objText(const Grid& g) {
  std::string s = "# bench_io grid\n";
  const size_t n = g.xyz.size() / 3;
  for (size_t v = 0; v < n; ++v)
    appendf(s, "v %.17g %.17g %.17g\n", g.xyz[3 * v], g.xyz[3 * v + 1], g.xyz[3 * v + 2]);
  s += "vt 0 0\nvn 0 0 1\ng grid\n";
  for (size_t t = 0; t < g.tris.size(); ++t) {
    const auto& f = g.tris[t];
    if (t % 3 == 0)
      appendf(s, "f %d %d %d\n", f[0] + 1, f[1] + 1, f[2] + 1);
    else if (t % 3 == 1)
      appendf(s, "f %d/1 %d/1 %d/1\n", f[0] + 1, f[1] + 1, f[2] + 1);
    else
      appendf(s, "f %d//1 %d//1 %d//1\n", f[0] + 1, f[1] + 1, f[2] + 1);
  }
  return s;
}

std::string plyText(const Grid& g, const std::string& format) {
  const size_t n = g.xyz.size() / 3;
  std::string s = "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(n) +
                  "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
                  std::to_string(g.tris.size()) +
                  "\nproperty list uchar int vertex_indices\nend_header\n";
  const bool ascii = format == "ascii", big = format == "binary_big_endian";
  for (size_t v = 0; v < n; ++v) {
    if (ascii) {
      appendf(s, "%.17g %.17g %.17g\n", g.xyz[3 * v], g.xyz[3 * v + 1], g.xyz[3 * v + 2]);
    } else {
      for (int k = 0; k < 3; ++k) appendBinary(s, g.xyz[3 * v + k], big);
    }
  }
  for (const auto& f : g.tris) {
    if (ascii) {
      appendf(s, "3 %d %d %d\n", f[0], f[1], f[2]);
    } else {
      s += '\3';
      for (int k = 0; k < 3; ++k) appendBinary(s, static_cast<int32_t>(f[k]), big);
    }
  }
  return s;
}

std::string stlText(const Grid& g, bool binary) {
  std::string s;
  if (binary) {
    s.assign(80, ' ');
    appendBinary(s, static_cast<uint32_t>(g.tris.size()), false);
  } else {
    s = "solid grid\n";
  }
  for (const auto& f : g.tris) {
    if (binary) {
      for (int k = 0; k < 3; ++k) appendBinary(s, 0.0f, false);
      for (int c = 0; c < 3; ++c)
        for (int k = 0; k < 3; ++k)
          appendBinary(s, static_cast<float>(g.xyz[3ull * f[c] + k]), false);
      s.append(2, '\0');
    } else {
      s += "  facet normal 0 0 1\n    outer loop\n";
      for (int c = 0; c < 3; ++c)
        appendf(s, "      vertex %.9g %.9g %.9g\n", static_cast<float>(g.xyz[3ull * f[c]]),
                static_cast<float>(g.xyz[3ull * f[c] + 1]),
                static_cast<float>(g.xyz[3ull * f[c] + 2]));
      s += "    endloop\n  endfacet\n";
    }
  }
  if (!binary) s += "endsolid grid\n";
  return s;
}

struct Format {
  const char* key;
  const char* label;
  const char* ext;
  double bytesPerVertex;  // of the file, roughly, for a grid (two triangles per vertex)
};

}  // namespace

int main(int argc, char** argv) {
  double mb = 80;
  int runs = 5;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--mb") && i + 1 < argc)
      mb = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--runs") && i + 1 < argc)
      runs = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--only") && i + 1 < argc)
      only = argv[++i];
    else {
      std::fprintf(stderr, "usage: bench_io [--mb N] [--runs N] [--only FORMAT]\n");
      return 2;
    }
  }
  const Format formats[] = {
      {"obj", "OBJ", "obj", 66 + 2 * 25},
      {"ply", "PLY ASCII", "ply", 60 + 2 * 24},
      {"ply_le", "PLY binary LE", "ply", 24 + 2 * 13},
      {"ply_be", "PLY binary BE", "ply", 24 + 2 * 13},
      {"stl", "STL ASCII", "stl", 2 * 180},
      {"stl_bin", "STL binary", "stl", 2 * 50},
  };
  const std::string dir = std::filesystem::temp_directory_path().string();
  std::printf("readPolygonSoup, median of %d reads, MB = 10^6 bytes\n", runs);
  std::printf("%-14s %10s %10s %10s %9s %9s\n", "format", "MB", "vertices", "faces", "median s",
              "MB/s");
  for (const auto& f : formats) {
    if (!only.empty() && only != f.key) continue;
    const int side = std::max(2, static_cast<int>(std::sqrt(mb * 1e6 / f.bytesPerVertex)));
    const Grid g = makeGrid(side, side);
    const std::string key = f.key;
    const std::string text = key == "obj"      ? objText(g)
                             : key == "ply"    ? plyText(g, "ascii")
                             : key == "ply_le" ? plyText(g, "binary_little_endian")
                             : key == "ply_be" ? plyText(g, "binary_big_endian")
                                               : stlText(g, key == "stl_bin");
    const std::string path = dir + "/rotpatch_bench_io_" + key + "." + f.ext;
    if (FILE* out = std::fopen(path.c_str(), "wb")) {
      std::fwrite(text.data(), 1, text.size(), out);
      std::fclose(out);
    } else {
      std::fprintf(stderr, "cannot write %s\n", path.c_str());
      return 1;
    }
    std::vector<double> times;
    size_t nv = 0, nf = 0;
    for (int r = 0; r < runs; ++r) {
      const auto t0 = Clock::now();
      auto soup = readPolygonSoup(path);
      times.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
      if (!soup) {
        std::fprintf(stderr, "%s\n", soup.status().message().c_str());
        return 1;
      }
      nv = soup->points.size();
      nf = soup->faces.size();
    }
    std::filesystem::remove(path);
    const double t = median(times);
    std::printf("%-14s %10.1f %10zu %10zu %9.3f %9.1f\n", f.label, text.size() / 1e6, nv, nf, t,
                text.size() / 1e6 / t);
    std::fflush(stdout);
  }
  return 0;
}
