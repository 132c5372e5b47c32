#include "geometry/input/mesh_io.h"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <sstream>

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

// The STL merge's table starts with a slot per this many corners (a closed mesh has a point per
// six corners; the table doubles whenever it is half full).
constexpr size_t kMergeCornersPerSlot = 3;
// PLY reserves the announced points or faces only where they take at most this many times the
// file's size (a header's counts are checked against the file's bytes, not against memory).
constexpr double kPlyReserveFileSizes = 2.0;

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

// The whole file in one string, read with one fread where its size is known (then until EOF,
// should it have grown).
Result<std::string> slurp(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Status::io(path + ": file does not exist");
  if (std::filesystem::is_directory(path, ec))
    return Status::io(path + ": is a directory, not a file");
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > kMaxMeshFileBytes)
    return fail(path, "file of " + std::to_string(bytes) + " bytes, larger than the " +
                          std::to_string(kMaxMeshFileBytes >> 20) + " MiB limit for a mesh");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> in(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!in) return Status::io(path + ": cannot be opened for reading");
  std::string text;
  text.resize(ec ? 0 : static_cast<size_t>(bytes));
  size_t got = text.empty() ? 0 : std::fread(text.data(), 1, text.size(), in.get());
  text.resize(got);
  char chunk[1 << 16];
  while (!std::ferror(in.get()) && !std::feof(in.get())) {
    const size_t n = std::fread(chunk, 1, sizeof chunk, in.get());
    text.append(chunk, n);
  }
  if (std::ferror(in.get())) return Status::io(path + ": read error");
  return text;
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

// ------------------------------------------------------------------------------ text scanning
// The OBJ, PLY and STL readers parse the file's text in place: a line or a token is a range
// [s, e) read as strtod and strtol read the NUL-terminated string of its characters, so that
// the soup is the one the getline / operator>> readers gave, bit for bit.

// isspace of the C locale (operator>> of the classic locale separates tokens at the same bytes).
inline bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r';
}
inline bool isDigit(char c) { return c >= '0' && c <= '9'; }

// strtod on [s, e) (no NUL inside): the end of the number, or nullptr if there is none. A plain
// decimal goes through std::from_chars (correctly rounded, as glibc's strtod); anything else
// (leading blanks or '+', inf, nan, hexadecimal, a result out of range) through strtod itself
// on a copy, so that what is accepted, and its value, are strtod's.
const char* scanDouble(const char* s, const char* e, double& out) {
  const char* d = s < e && *s == '-' ? s + 1 : s;
  if (d < e && (isDigit(*d) || *d == '.')) {
    const auto [ptr, ec] = std::from_chars(s, e, out);
    if (ec == std::errc() && !(ptr < e && (*ptr == 'x' || *ptr == 'X'))) return ptr;
  }
  // strtod reads no further than the blanks before the number and the run of non-blanks after.
  const char* q = s;
  while (q < e && isSpace(*q)) ++q;
  while (q < e && !isSpace(*q)) ++q;
  const std::string copy(s, q);
  char* end = nullptr;
  out = std::strtod(copy.c_str(), &end);
  if (end == copy.c_str()) return nullptr;
  return s + (end - copy.c_str());
}

// strtol(s, &end, 10) on [s, e) (no NUL inside): the end of the number, or nullptr if there is
// none; out of range saturates to LONG_MIN / LONG_MAX as strtol does.
const char* scanLong(const char* s, const char* e, long& out) {
  while (s < e && isSpace(*s)) ++s;
  bool negative = false;
  if (s < e && (*s == '+' || *s == '-')) negative = *s++ == '-';
  if (!(s < e && isDigit(*s))) return nullptr;
  const unsigned long limit =
      negative ? 0ul - static_cast<unsigned long>(LONG_MIN) : static_cast<unsigned long>(LONG_MAX);
  unsigned long v = 0;
  bool over = false;
  for (; s < e && isDigit(*s); ++s) {
    const unsigned long dgt = static_cast<unsigned long>(*s - '0');
    if (over || v > (limit - dgt) / 10)
      over = true;
    else
      v = v * 10 + dgt;
  }
  if (over)
    out = negative ? LONG_MIN : LONG_MAX;
  else
    out = negative ? static_cast<long>(0ul - v) : static_cast<long>(v);
  return s;
}

// Whitespace-separated tokens of [p, end), as operator>> gives them.
struct Tokens {
  const char* p;
  const char* end;
  // The next token as [s, e); false at the end.
  bool next(const char*& s, const char*& e) {
    while (p < end && isSpace(*p)) ++p;
    if (p == end) return false;
    s = p;
    while (p < end && !isSpace(*p)) ++p;
    e = p;
    return true;
  }
};

// strtod on a token's c_str(): its characters up to the first NUL; false if no number starts it.
bool tokenDouble(const char* s, const char* e, double& out) {
  if (const void* nul = std::memchr(s, 0, static_cast<size_t>(e - s)))
    e = static_cast<const char*>(nul);
  return scanDouble(s, e, out) != nullptr;
}

bool tokenIs(const char* s, const char* e, const char* word) {
  const size_t n = std::strlen(word);
  return static_cast<size_t>(e - s) == n && std::memcmp(s, word, n) == 0;
}

// ---------------------------------------------------------------------------------------- OBJ
// Line by line as getline did: a line ends at '\n', one '\r' before it is dropped, and the
// line is read up to its first NUL (its c_str()).
Result<PolygonSoup> readObj(const std::string& path, const std::string& text) {
  PolygonSoup soup;
  std::string group;    // the current `g` name
  int groupIndex = -1;  // its index in soup.groups, -2 while not looked up yet
  std::vector<int> face;
  size_t lineNo = 0;
  const char* p = text.data();
  const char* const end = p + text.size();
  while (p < end) {
    const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)));
    const char* s = p;
    size_t length = static_cast<size_t>((nl ? nl : end) - p);
    p = nl ? nl + 1 : end;
    ++lineNo;
    if (length > 0 && s[length - 1] == '\r') --length;
    if (const void* nul = std::memchr(s, 0, length))
      length = static_cast<size_t>(static_cast<const char*>(nul) - s);
    const char* const e = s + length;
    while (s < e && (*s == ' ' || *s == '\t')) ++s;
    if (e - s < 1) continue;
    const char c1 = e - s > 1 ? s[1] : 0;
    if (s[0] == 'v' && (c1 == ' ' || c1 == '\t')) {
      s += 2;
      Vec3 v;
      for (int k = 0; k < 3; ++k) {
        while (s < e && (*s == ' ' || *s == '\t')) ++s;
        s = scanDouble(s, e, v[k]);
        if (!s) return fail(path, "line " + std::to_string(lineNo) + ": malformed vertex");
      }
      if (!v.allFinite())
        return fail(path, "line " + std::to_string(lineNo) + ": non-finite coordinate");
      soup.points.push_back(v);
    } else if (s[0] == 'f' && (c1 == ' ' || c1 == '\t')) {
      s += 2;
      face.clear();
      const long n = static_cast<long>(soup.points.size());
      while (true) {
        while (s < e && (*s == ' ' || *s == '\t')) ++s;
        if (s == e || *s == '#') break;
        long idx = 0;
        const char* after = scanLong(s, e, idx);
        if (!after || idx == 0)
          return fail(path, "line " + std::to_string(lineNo) + ": malformed face");
        s = after;
        while (s < e && *s != ' ' && *s != '\t') ++s;  // skip /vt/vn
        const long i = idx > 0 ? idx - 1 : n + idx;
        if (i < 0 || i >= n)
          return fail(path, "line " + std::to_string(lineNo) + ": face index " +
                                std::to_string(idx) + " out of range");
        face.push_back(static_cast<int>(i));
      }
      if (face.size() < 3)
        return fail(path, "line " + std::to_string(lineNo) + ": face with fewer than 3 corners");
      // soup.addFace(face, group), with the group's index looked up once per `g` line.
      if (!group.empty() || !soup.faceGroup.empty()) {
        soup.faceGroup.resize(soup.faces.size(), -1);
        if (!group.empty() && groupIndex == -2) {
          groupIndex = static_cast<int>(std::find(soup.groups.begin(), soup.groups.end(), group) -
                                        soup.groups.begin());
          if (groupIndex == static_cast<int>(soup.groups.size())) soup.groups.push_back(group);
        }
        soup.faceGroup.push_back(group.empty() ? -1 : groupIndex);
      }
      soup.faces.emplace_back(face.begin(), face.end());
    } else if (s[0] == 'g' && (c1 == ' ' || c1 == '\t' || c1 == 0)) {
      const char* b = s + 1;
      while (b < e && (*b == ' ' || *b == '\t')) ++b;
      const char* t = e;
      while (t > b && (t[-1] == ' ' || t[-1] == '\t')) --t;
      group.assign(b, t);
      groupIndex = group.empty() ? -1 : -2;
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
// Merges points with equal coordinates (== per coordinate, so 0 and -0 are one point), keeping
// the first of each in the order of first occurrence: an open-addressing hash table, sized for a
// closed mesh (a point in about six triangles) and doubled whenever it is half full.
void mergeExactDuplicates(PolygonSoup& soup) {
  auto bits = [](double x) {
    x = x == 0.0 ? 0.0 : x;  // -0 hashes as 0
    uint64_t b;
    std::memcpy(&b, &x, 8);
    return b;
  };
  auto hash = [&](const Vec3& p) {
    uint64_t h = bits(p.x()) * 0x9E3779B97F4A7C15ull;
    h = (h ^ (h >> 29) ^ bits(p.y())) * 0xBF58476D1CE4E5B9ull;
    h = (h ^ (h >> 32) ^ bits(p.z())) * 0x94D049BB133111EBull;
    return static_cast<size_t>(h ^ (h >> 31));
  };
  const size_t n = soup.points.size();
  std::vector<Vec3> pts;
  std::vector<int> remap(n);
  size_t capacity = 64;
  while (capacity < n / kMergeCornersPerSlot) capacity *= 2;
  std::vector<int> table(capacity, -1);
  for (size_t i = 0; i < n; ++i) {
    const Vec3& p = soup.points[i];
    size_t slot = hash(p) & (capacity - 1);
    while (true) {
      const int k = table[slot];
      if (k < 0) {
        table[slot] = static_cast<int>(pts.size());
        remap[i] = static_cast<int>(pts.size());
        pts.push_back(p);
        break;
      }
      const Vec3& q = pts[static_cast<size_t>(k)];
      if (q.x() == p.x() && q.y() == p.y() && q.z() == p.z()) {
        remap[i] = k;
        break;
      }
      slot = (slot + 1) & (capacity - 1);
    }
    if (2 * pts.size() > capacity) {  // rehash into twice the slots
      capacity *= 2;
      table.assign(capacity, -1);
      for (size_t k = 0; k < pts.size(); ++k) {
        size_t s = hash(pts[k]) & (capacity - 1);
        while (table[s] >= 0) s = (s + 1) & (capacity - 1);
        table[s] = static_cast<int>(k);
      }
    }
  }
  for (auto& f : soup.faces)
    for (int& v : f) v = remap[static_cast<size_t>(v)];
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
    soup.points.reserve(3ull * n);
    soup.faces.reserve(n);
    for (uint32_t t = 0; t < n; ++t) {
      const char* rec = text.data() + 84 + 50ull * t;
      const int first = static_cast<int>(soup.points.size());
      for (int c = 0; c < 3; ++c) {
        float xyz[3];
        std::memcpy(xyz, rec + 12 + 12 * c, 12);
        Vec3 p(xyz[0], xyz[1], xyz[2]);
        ROTPATCH_RETURN_IF_ERROR(checkFinite(path, p, soup.points.size()));
        soup.points.push_back(p);
      }
      soup.faces.push_back({first, first + 1, first + 2});
    }
  } else {
    // Tokens as operator>> split them; a coordinate is strtod on the token's c_str().
    Tokens in{text.data(), text.data() + text.size()};
    const char *s = nullptr, *e = nullptr;
    if (!in.next(s, e) || !tokenIs(s, e, "solid"))
      return fail(path, "not an STL file (neither ASCII 'solid' nor binary)");
    std::vector<int> face;
    while (in.next(s, e)) {
      if (tokenIs(s, e, "vertex")) {
        Vec3 p;
        bool ok = true;
        for (int k = 0; k < 3 && ok; ++k) {
          const char *a = nullptr, *b = nullptr;
          ok = in.next(a, b) && tokenDouble(a, b, p[k]);
        }
        if (!ok)
          return fail(path, "malformed vertex in facet " + std::to_string(soup.faces.size() + 1));
        ROTPATCH_RETURN_IF_ERROR(checkFinite(path, p, soup.points.size()));
        face.push_back(static_cast<int>(soup.points.size()));
        soup.points.push_back(p);
      } else if (tokenIs(s, e, "endfacet")) {
        if (face.size() != 3) return fail(path, "facet without three vertices");
        soup.faces.emplace_back(face.begin(), face.end());
        face.clear();
      }
    }
  }
  mergeExactDuplicates(soup);
  return soup;
}

// ---------------------------------------------------------------------------------------- PLY
enum class PlyType { kNone, kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

struct PlyProperty {
  std::string name, type, countType;  // countType non-empty for lists
  PlyType typeCode = PlyType::kNone, countCode = PlyType::kNone;
};
struct PlyElement {
  std::string name;
  long count = 0;
  std::vector<PlyProperty> props;
};

PlyType plyType(const std::string& t) {
  if (t == "char" || t == "int8") return PlyType::kInt8;
  if (t == "uchar" || t == "uint8") return PlyType::kUint8;
  if (t == "short" || t == "int16") return PlyType::kInt16;
  if (t == "ushort" || t == "uint16") return PlyType::kUint16;
  if (t == "int" || t == "int32") return PlyType::kInt32;
  if (t == "uint" || t == "uint32") return PlyType::kUint32;
  if (t == "float" || t == "float32") return PlyType::kFloat32;
  if (t == "double" || t == "float64") return PlyType::kFloat64;
  return PlyType::kNone;
}

int plyTypeSize(PlyType t) {
  switch (t) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
    case PlyType::kNone:
      break;
  }
  return 0;
}
int plyTypeSize(const std::string& t) { return plyTypeSize(plyType(t)); }

template <class T>
T plyLoad(const char* p, bool swap) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

// One binary value of type t at p as a double.
double plyReadBinary(const char* p, PlyType t, bool swap) {
  switch (t) {
    case PlyType::kInt8:
      return static_cast<int8_t>(*p);
    case PlyType::kUint8:
      return static_cast<unsigned char>(*p);
    case PlyType::kInt16:
      return plyLoad<int16_t>(p, swap);
    case PlyType::kUint16:
      return plyLoad<uint16_t>(p, swap);
    case PlyType::kInt32:
      return plyLoad<int32_t>(p, swap);
    case PlyType::kUint32:
      return plyLoad<uint32_t>(p, swap);
    case PlyType::kFloat32:
      return plyLoad<float>(p, swap);
    case PlyType::kFloat64:
    case PlyType::kNone:
      break;
  }
  return plyLoad<double>(p, swap);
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
      p.typeCode = plyType(p.type);
      p.countCode = p.countType.empty() ? PlyType::kNone : plyType(p.countType);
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
  // ASCII: tokens as operator>> split them, each strtod on its c_str(); binary: in place.
  Tokens atext{text.data() + bodyStart, text.data() + text.size()};
  size_t pos = bodyStart;
  auto readValue = [&](PlyType type, double& v) -> bool {
    if (ascii) {
      const char *s = nullptr, *e = nullptr;
      return atext.next(s, e) && tokenDouble(s, e, v);
    }
    const size_t n = static_cast<size_t>(plyTypeSize(type));
    if (pos + n > text.size()) return false;
    v = plyReadBinary(text.data() + pos, type, swap);
    pos += n;
    return true;
  };
  std::vector<int> face;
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
    // Room for the announced points or faces where that is at most kPlyReserveFileSizes files.
    const double budget = kPlyReserveFileSizes * static_cast<double>(text.size());
    if (isVertex && static_cast<double>(e.count) * sizeof(Vec3) <= budget)
      soup.points.reserve(soup.points.size() + static_cast<size_t>(e.count));
    if (isFace && iface >= 0 &&
        static_cast<double>(e.count) * (sizeof(std::vector<int>) + 12) <= budget)
      soup.faces.reserve(soup.faces.size() + static_cast<size_t>(e.count));
    for (long i = 0; i < e.count; ++i) {
      Vec3 p = Vec3::Zero();
      face.clear();
      for (size_t k = 0; k < e.props.size(); ++k) {
        const auto& prop = e.props[k];
        if (prop.countType.empty()) {
          double v;
          if (!readValue(prop.typeCode, v)) return fail(path, "PLY data ends early in " + e.name);
          if (static_cast<int>(k) == ix) p.x() = v;
          if (static_cast<int>(k) == iy) p.y() = v;
          if (static_cast<int>(k) == iz) p.z() = v;
        } else {
          double cnt;
          if (!readValue(prop.countCode, cnt) || !(cnt >= 0))
            return fail(path, "PLY data ends early in " + e.name);
          if (cnt > static_cast<double>(bodyBytes))
            return tooMany(path, e.name + " " + std::to_string(i + 1), cnt, "list entries",
                           text.size());
          const bool keep = isFace && static_cast<int>(k) == iface;
          for (long j = 0; j < static_cast<long>(cnt); ++j) {
            double v;
            if (!readValue(prop.typeCode, v)) return fail(path, "PLY data ends early in " + e.name);
            // An index that no int holds is out of range (reported below).
            const bool fits = v >= 0 && v < static_cast<double>(std::numeric_limits<int>::max());
            if (keep) face.push_back(fits ? static_cast<int>(v) : -1);
          }
        }
      }
      if (isVertex) {
        ROTPATCH_RETURN_IF_ERROR(checkFinite(path, p, soup.points.size()));
        soup.points.push_back(p);
      } else if (isFace && iface >= 0) {
        if (face.size() < 3)
          return fail(path, "face " + std::to_string(i + 1) + " with fewer than 3 corners");
        soup.faces.emplace_back(face.begin(), face.end());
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
