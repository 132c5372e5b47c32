#include "geometry/input/mesh_io.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <unordered_map>

#include "geometry/core/atomic_file.h"

namespace rotpatch::geometry {

std::string fileExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (!ext.empty() && ext[0] == '.') ext = ext.substr(1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

namespace {

Status fail(const std::string& path, const std::string& what) {
  return Status::invalidInput(path + ": " + what);
}

bool parseDouble(const char*& s, double& out) {
  while (*s == ' ' || *s == '\t') ++s;
  char* end = nullptr;
  out = std::strtod(s, &end);
  if (end == s) return false;
  s = end;
  return true;
}

Result<std::string> slurp(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Status::io(path + ": file does not exist");
  if (std::filesystem::is_directory(path, ec))
    return Status::io(path + ": is a directory, not a file");
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > kMaxMeshFileBytes)
    return fail(path, "file of " + std::to_string(bytes) + " bytes, larger than the " +
                          std::to_string(kMaxMeshFileBytes >> 20) + " MiB limit for a mesh");
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::io(path + ": cannot be opened for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return Status::io(path + ": read error");
  return ss.str();
}

// "announces N <what>, more than the file's B bytes can hold": a count refused before anything
// is allocated for it.
Status tooMany(const std::string& path, const std::string& header, double count,
               const std::string& what, size_t bytes) {
  char n[32];
  std::snprintf(n, sizeof n, count < 1e15 ? "%.0f" : "%.3g", count);
  return fail(path, header + " announces " + n + " " + what + ", more than the file's " +
                        std::to_string(bytes) + " bytes can hold");
}

Status checkFinite(const std::string& path, const Vec3& p, size_t index) {
  if (!p.allFinite())
    return fail(path, "non-finite coordinate at vertex " + std::to_string(index + 1));
  return Status::ok();
}

// ---------------------------------------------------------------------------------------- OBJ
Result<PolygonSoup> readObj(const std::string& path, const std::string& text) {
  PolygonSoup soup;
  std::string group;
  std::istringstream in(text);
  std::string line;
  size_t lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const char* s = line.c_str();
    while (*s == ' ' || *s == '\t') ++s;
    if (s[0] == 'v' && (s[1] == ' ' || s[1] == '\t')) {
      s += 2;
      Vec3 p;
      for (int k = 0; k < 3; ++k) {
        if (!parseDouble(s, p[k]))
          return fail(path, "line " + std::to_string(lineNo) + ": malformed vertex");
      }
      if (!p.allFinite())
        return fail(path, "line " + std::to_string(lineNo) + ": non-finite coordinate");
      soup.points.push_back(p);
    } else if (s[0] == 'f' && (s[1] == ' ' || s[1] == '\t')) {
      s += 2;
      std::vector<int> face;
      while (true) {
        while (*s == ' ' || *s == '\t') ++s;
        if (*s == 0 || *s == '#') break;
        char* end = nullptr;
        long idx = std::strtol(s, &end, 10);
        if (end == s || idx == 0)
          return fail(path, "line " + std::to_string(lineNo) + ": malformed face");
        s = end;
        while (*s && *s != ' ' && *s != '\t') ++s;  // skip /vt/vn
        long n = static_cast<long>(soup.points.size());
        long i = idx > 0 ? idx - 1 : n + idx;
        if (i < 0 || i >= n)
          return fail(path, "line " + std::to_string(lineNo) + ": face index " +
                                std::to_string(idx) + " out of range");
        face.push_back(static_cast<int>(i));
      }
      if (face.size() < 3)
        return fail(path, "line " + std::to_string(lineNo) + ": face with fewer than 3 corners");
      soup.addFace(std::move(face), group);
    } else if (s[0] == 'g' && (s[1] == ' ' || s[1] == '\t' || s[1] == 0)) {
      std::string name = s + 1;
      name.erase(0, name.find_first_not_of(" \t"));
      name.erase(name.find_last_not_of(" \t") + 1);
      group = name;
    }
  }
  return soup;
}

// ---------------------------------------------------------------------------------------- OFF
Result<PolygonSoup> readOff(const std::string& path, const std::string& text) {
  // Strip comments, then read tokens.
  std::string clean;
  clean.reserve(text.size());
  bool comment = false;
  for (char c : text) {
    if (c == '#') comment = true;
    if (c == '\n') comment = false;
    if (!comment) clean += c;
  }
  std::istringstream in(clean);
  std::string header;
  in >> header;
  if (header.size() < 3 || header.substr(header.size() - 3) != "OFF")
    return fail(path, "not an OFF file (header '" + header + "')");
  const bool colored = header.find('C') != std::string::npos;
  const bool normals = header.find('N') != std::string::npos;
  long nv = -1, nf = -1, ne = -1;
  if (!(in >> nv >> nf >> ne) || nv < 0 || nf < 0) return fail(path, "malformed OFF counts");
  // A vertex is at least three numbers and a face four, each a digit and a separator.
  if (6.0 * static_cast<double>(nv) + 8.0 * static_cast<double>(nf) > clean.size() + 1.0)
    return tooMany(path, "OFF header", static_cast<double>(nv), "vertices and " +
                   std::to_string(nf) + " faces", text.size());
  PolygonSoup soup;
  std::string rest;
  std::getline(in, rest);
  for (long i = 0; i < nv; ++i) {
    std::string line;
    if (!std::getline(in, line)) return fail(path, "fewer vertices than announced");
    if (line.find_first_not_of(" \t\r") == std::string::npos) {
      --i;
      continue;
    }
    const char* s = line.c_str();
    Vec3 p;
    for (int k = 0; k < 3; ++k)
      if (!parseDouble(s, p[k])) return fail(path, "malformed vertex " + std::to_string(i + 1));
    (void)colored;
    (void)normals;
    ROTPATCH_RETURN_IF_ERROR(checkFinite(path, p, i));
    soup.points.push_back(p);
  }
  for (long f = 0; f < nf; ++f) {
    long k;
    if (!(in >> k) || k < 3) return fail(path, "malformed face " + std::to_string(f + 1));
    if (2.0 * static_cast<double>(k) > clean.size())
      return tooMany(path, "face " + std::to_string(f + 1), static_cast<double>(k), "corners",
                     text.size());
    std::vector<int> face;
    for (long j = 0; j < k; ++j) {
      long idx;
      if (!(in >> idx)) return fail(path, "malformed face " + std::to_string(f + 1));
      if (idx < 0 || idx >= nv)
        return fail(path, "face " + std::to_string(f + 1) + ": index out of range");
      face.push_back(static_cast<int>(idx));
    }
    std::getline(in, rest);  // colours
    soup.addFace(std::move(face));
  }
  return soup;
}

// ---------------------------------------------------------------------------------------- STL
void mergeExactDuplicates(PolygonSoup& soup) {
  std::map<std::array<double, 3>, int> index;
  std::vector<Vec3> pts;
  std::vector<int> remap(soup.points.size());
  for (size_t i = 0; i < soup.points.size(); ++i) {
    std::array<double, 3> key{soup.points[i].x(), soup.points[i].y(), soup.points[i].z()};
    auto [it, inserted] = index.emplace(key, static_cast<int>(pts.size()));
    if (inserted) pts.push_back(soup.points[i]);
    remap[i] = it->second;
  }
  for (auto& f : soup.faces)
    for (int& v : f) v = remap[v];
  soup.points = std::move(pts);
}

Result<PolygonSoup> readStl(const std::string& path, const std::string& text) {
  PolygonSoup soup;
  const bool binarySize = text.size() >= 84 && [&] {
    uint32_t n;
    std::memcpy(&n, text.data() + 80, 4);
    return text.size() == 84 + 50ull * n;
  }();
  if (binarySize) {
    uint32_t n;
    std::memcpy(&n, text.data() + 80, 4);
    for (uint32_t t = 0; t < n; ++t) {
      const char* rec = text.data() + 84 + 50ull * t;
      std::vector<int> face;
      for (int c = 0; c < 3; ++c) {
        float xyz[3];
        std::memcpy(xyz, rec + 12 + 12 * c, 12);
        Vec3 p(xyz[0], xyz[1], xyz[2]);
        ROTPATCH_RETURN_IF_ERROR(checkFinite(path, p, soup.points.size()));
        face.push_back(static_cast<int>(soup.points.size()));
        soup.points.push_back(p);
      }
      soup.addFace(std::move(face));
    }
  } else {
    std::istringstream in(text);
    std::string tok;
    in >> tok;
    if (tok != "solid") return fail(path, "not an STL file (neither ASCII 'solid' nor binary)");
    std::vector<int> face;
    while (in >> tok) {
      if (tok == "vertex") {
        std::string xs, ys, zs;
        in >> xs >> ys >> zs;
        Vec3 p;
        const char* s;
        s = xs.c_str();
        bool ok = parseDouble(s, p[0]);
        s = ys.c_str();
        ok = ok && parseDouble(s, p[1]);
        s = zs.c_str();
        ok = ok && parseDouble(s, p[2]);
        if (!ok)
          return fail(path, "malformed vertex in facet " + std::to_string(soup.faces.size() + 1));
        ROTPATCH_RETURN_IF_ERROR(checkFinite(path, p, soup.points.size()));
        face.push_back(static_cast<int>(soup.points.size()));
        soup.points.push_back(p);
      } else if (tok == "endfacet") {
        if (face.size() != 3) return fail(path, "facet without three vertices");
        soup.addFace(std::move(face));
        face.clear();
      }
    }
  }
  mergeExactDuplicates(soup);
  return soup;
}

// ---------------------------------------------------------------------------------------- PLY
struct PlyProperty {
  std::string name, type, countType;  // countType non-empty for lists
};
struct PlyElement {
  std::string name;
  long count = 0;
  std::vector<PlyProperty> props;
};

int plyTypeSize(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

double plyReadBinary(const char* p, const std::string& t, bool swap) {
  unsigned char b[8];
  int n = plyTypeSize(t);
  std::memcpy(b, p, n);
  if (swap) std::reverse(b, b + n);
  if (t == "char" || t == "int8") return static_cast<int8_t>(b[0]);
  if (t == "uchar" || t == "uint8") return b[0];
  if (t == "short" || t == "int16") {
    int16_t v;
    std::memcpy(&v, b, 2);
    return v;
  }
  if (t == "ushort" || t == "uint16") {
    uint16_t v;
    std::memcpy(&v, b, 2);
    return v;
  }
  if (t == "int" || t == "int32") {
    int32_t v;
    std::memcpy(&v, b, 4);
    return v;
  }
  if (t == "uint" || t == "uint32") {
    uint32_t v;
    std::memcpy(&v, b, 4);
    return v;
  }
  if (t == "float" || t == "float32") {
    float v;
    std::memcpy(&v, b, 4);
    return v;
  }
  double v;
  std::memcpy(&v, b, 8);
  return v;
}

Result<PolygonSoup> readPly(const std::string& path, const std::string& text) {
  if (text.compare(0, 3, "ply") != 0) return fail(path, "not a PLY file (no 'ply' magic)");
  size_t headerEnd = text.find("end_header");
  if (headerEnd == std::string::npos) return fail(path, "PLY header without end_header");
  size_t bodyStart = text.find('\n', headerEnd);
  if (bodyStart == std::string::npos) return fail(path, "PLY file ends after its header");
  ++bodyStart;
  std::istringstream hdr(text.substr(0, headerEnd));
  std::string line, format;
  std::vector<PlyElement> elements;
  while (std::getline(hdr, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string kw;
    ls >> kw;
    if (kw == "format") {
      ls >> format;
    } else if (kw == "element") {
      PlyElement e;
      if (!(ls >> e.name >> e.count) || e.count < 0)
        return fail(path, "malformed PLY element line '" + line + "'");
      elements.push_back(e);
    } else if (kw == "property") {
      if (elements.empty()) return fail(path, "PLY property before any element");
      PlyProperty p;
      std::string t;
      ls >> t;
      if (t == "list") {
        ls >> p.countType >> p.type >> p.name;
      } else {
        p.type = t;
        ls >> p.name;
      }
      if (plyTypeSize(p.type) == 0 || (!p.countType.empty() && plyTypeSize(p.countType) == 0))
        return fail(path, "PLY property '" + p.name + "' of unknown type");
      elements.back().props.push_back(p);
    }
  }
  const bool ascii = format == "ascii";
  const bool little = format == "binary_little_endian";
  if (!ascii && !little && format != "binary_big_endian")
    return fail(path, "PLY format '" + format + "' not supported");
  const bool swap = !ascii && !little;  // this machine is little-endian
  // The fewest bytes the elements announced can take: binary, their fixed-size values and list
  // counts; ASCII, a digit and a separator per value. An element without properties counts one.
  const size_t bodyBytes = text.size() - bodyStart;
  double leastBytes = 0.0;
  for (const auto& e : elements) {
    double each = 0.0;
    for (const auto& p : e.props)
      each += ascii ? 2.0 : plyTypeSize(p.countType.empty() ? p.type : p.countType);
    leastBytes += static_cast<double>(e.count) * std::max(each, 1.0);
    if (leastBytes > bodyBytes + 1.0)
      return tooMany(path, "PLY header", static_cast<double>(e.count), e.name + " elements",
                     text.size());
  }

  PolygonSoup soup;
  std::istringstream atext(ascii ? text.substr(bodyStart) : std::string());
  size_t pos = bodyStart;
  auto readValue = [&](const std::string& type, double& v) -> bool {
    if (ascii) {
      std::string tok;
      if (!(atext >> tok)) return false;
      const char* s = tok.c_str();
      return parseDouble(s, v);
    }
    int n = plyTypeSize(type);
    if (pos + n > text.size()) return false;
    v = plyReadBinary(text.data() + pos, type, swap);
    pos += n;
    return true;
  };
  for (const auto& e : elements) {
    int ix = -1, iy = -1, iz = -1, iface = -1;
    for (size_t k = 0; k < e.props.size(); ++k) {
      const auto& p = e.props[k];
      if (p.name == "x") ix = static_cast<int>(k);
      if (p.name == "y") iy = static_cast<int>(k);
      if (p.name == "z") iz = static_cast<int>(k);
      if (!p.countType.empty() && (p.name == "vertex_indices" || p.name == "vertex_index"))
        iface = static_cast<int>(k);
    }
    const bool isVertex = e.name == "vertex";
    const bool isFace = e.name == "face";
    if (isVertex && (ix < 0 || iy < 0 || iz < 0))
      return fail(path, "PLY vertex element without x, y, z");
    for (long i = 0; i < e.count; ++i) {
      Vec3 p = Vec3::Zero();
      std::vector<int> face;
      for (size_t k = 0; k < e.props.size(); ++k) {
        const auto& prop = e.props[k];
        if (prop.countType.empty()) {
          double v;
          if (!readValue(prop.type, v)) return fail(path, "PLY data ends early in " + e.name);
          if (static_cast<int>(k) == ix) p.x() = v;
          if (static_cast<int>(k) == iy) p.y() = v;
          if (static_cast<int>(k) == iz) p.z() = v;
        } else {
          double cnt;
          if (!readValue(prop.countType, cnt) || !(cnt >= 0))
            return fail(path, "PLY data ends early in " + e.name);
          if (cnt > static_cast<double>(bodyBytes))
            return tooMany(path, e.name + " " + std::to_string(i + 1), cnt, "list entries",
                           text.size());
          for (long j = 0; j < static_cast<long>(cnt); ++j) {
            double v;
            if (!readValue(prop.type, v)) return fail(path, "PLY data ends early in " + e.name);
            // An index that no int holds is out of range (reported below).
            const bool fits = v >= 0 && v < static_cast<double>(std::numeric_limits<int>::max());
            if (isFace && static_cast<int>(k) == iface) face.push_back(fits ? static_cast<int>(v) : -1);
          }
        }
      }
      if (isVertex) {
        ROTPATCH_RETURN_IF_ERROR(checkFinite(path, p, soup.points.size()));
        soup.points.push_back(p);
      } else if (isFace && iface >= 0) {
        if (face.size() < 3)
          return fail(path, "face " + std::to_string(i + 1) + " with fewer than 3 corners");
        soup.addFace(std::move(face));
      }
    }
  }
  for (size_t f = 0; f < soup.faces.size(); ++f)
    for (int v : soup.faces[f])
      if (v < 0 || v >= static_cast<int>(soup.points.size()))
        return fail(path, "face " + std::to_string(f + 1) + ": index out of range");
  return soup;
}

}  // namespace

Result<PolygonSoup> readPolygonSoup(const std::string& path) {
  const std::string ext = fileExtension(path);
  if (ext != "obj" && ext != "ply" && ext != "off" && ext != "stl")
    return fail(path, "unknown format '" + ext + "' (expected .obj, .ply, .off or .stl)");
  auto text = slurp(path);
  if (!text) return text.status();
  if (text->find_first_not_of(" \t\r\n") == std::string::npos) return fail(path, "file is empty");
  Result<PolygonSoup> soup = ext == "obj"   ? readObj(path, *text)
                             : ext == "off" ? readOff(path, *text)
                             : ext == "stl" ? readStl(path, *text)
                                            : readPly(path, *text);
  if (!soup) return soup;
  if (soup->points.empty()) return fail(path, "no vertices");
  if (soup->faces.empty()) return fail(path, "no faces");
  return soup;
}

Status writeObj(const std::string& path, const PolygonSoup& soup, const std::string& header) {
  return writeFileAtomically(path, [&](std::ostream& out) {
    if (!header.empty()) {
      std::istringstream h(header);
      std::string line;
      while (std::getline(h, line)) out << "# " << line << "\n";
    }
    char buf[96];
    for (const auto& p : soup.points) {
      std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g\n", p.x(), p.y(), p.z());
      out << buf;
    }
    int current = -2;
    for (size_t f = 0; f < soup.faces.size(); ++f) {
      int g = f < soup.faceGroup.size() ? soup.faceGroup[f] : -1;
      if (!soup.faceGroup.empty() && g != current) {
        out << "g " << (g >= 0 ? soup.groups[g] : std::string("default")) << "\n";
        current = g;
      }
      out << "f";
      for (int v : soup.faces[f]) out << " " << v + 1;
      out << "\n";
    }
    return true;
  });
}

}  // namespace rotpatch::geometry
