#include "exporters/step_assembly.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

namespace rotpatch {

namespace {

struct Entity {
  long id = 0;
  std::string body;  ///< the text after "=", without the final ';'
};

struct StepText {
  std::string header;  ///< between "HEADER;" and its "ENDSEC;"
  std::vector<Entity> entities;
};

/// Splits a Part 21 file into its header and DATA entities (strings may hold ';' and '#').
bool parseStepText(const std::string& s, StepText& out) {
  const size_t h0 = s.find("HEADER;"), h1 = s.find("ENDSEC;", h0);
  const size_t d0 = s.find("DATA;", h1);
  if (h0 == std::string::npos || h1 == std::string::npos || d0 == std::string::npos) return false;
  out.header = s.substr(h0 + 7, h1 - h0 - 7);
  size_t i = d0 + 5;
  const size_t n = s.size();
  while (true) {
    while (i < n && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    if (i >= n) return false;
    if (s.compare(i, 7, "ENDSEC;") == 0) return true;
    if (s[i] != '#') return false;
    ++i;
    long id = 0;
    if (i >= n || !std::isdigit(static_cast<unsigned char>(s[i]))) return false;
    while (i < n && std::isdigit(static_cast<unsigned char>(s[i]))) id = id * 10 + (s[i++] - '0');
    while (i < n && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    if (i >= n || s[i] != '=') return false;
    ++i;
    std::string body;
    bool quoted = false;
    for (; i < n; ++i) {
      const char c = s[i];
      if (c == '\'') quoted = !quoted;  // '' inside a string toggles twice
      if (!quoted && c == ';') break;
      if (!quoted && (c == '\n' || c == '\r')) {
        // Line breaks outside strings carry no meaning; OpenCASCADE indents continuation lines.
        while (!body.empty() && body.back() == ' ') body.pop_back();
        while (i + 1 < n && (s[i + 1] == ' ' || s[i + 1] == '\n' || s[i + 1] == '\r')) ++i;
        body += ' ';
        continue;
      }
      body += c;
    }
    if (i >= n) return false;
    ++i;  // ';'
    size_t b = 0;
    while (b < body.size() && body[b] == ' ') ++b;
    out.entities.push_back({id, body.substr(b)});
  }
}

/// Rewrites "#<id>" outside strings through `map`; with `digits` > 0 also rewrites every real
/// number outside strings with that many significant digits (integers stay as they are).
template <class Map>
std::string renumber(const std::string& body, const Map& map, int digits = 0) {
  std::string out;
  out.reserve(body.size() + 8);
  bool quoted = false;
  const size_t n = body.size();
  for (size_t i = 0; i < n; ++i) {
    const char c = body[i];
    if (c == '\'') quoted = !quoted;
    if (!quoted && c == '#' && i + 1 < n && std::isdigit(static_cast<unsigned char>(body[i + 1]))) {
      long id = 0;
      size_t k = i + 1;
      while (k < n && std::isdigit(static_cast<unsigned char>(body[k])))
        id = id * 10 + (body[k++] - '0');
      out += '#';
      out += std::to_string(map(id));
      i = k - 1;
      continue;
    }
    const bool startsNumber = std::isdigit(static_cast<unsigned char>(c)) ||
                              ((c == '-' || c == '+') && i + 1 < n &&
                               std::isdigit(static_cast<unsigned char>(body[i + 1])));
    const bool afterName = i > 0 && (std::isalnum(static_cast<unsigned char>(body[i - 1])) ||
                                     body[i - 1] == '_' || body[i - 1] == '.');
    if (!quoted && digits > 0 && startsNumber && !afterName) {
      size_t k = i + 1;
      bool real = false;
      while (k < n) {
        const char d = body[k];
        if (std::isdigit(static_cast<unsigned char>(d))) {
          ++k;
        } else if (d == '.' || d == 'E' || d == 'e') {
          real = true;
          ++k;
          if ((d == 'E' || d == 'e') && k < n && (body[k] == '-' || body[k] == '+')) ++k;
        } else {
          break;
        }
      }
      const std::string token = body.substr(i, k - i);
      out += real ? stepReal(std::strtod(token.c_str(), nullptr), digits) : token;
      i = k - 1;
      continue;
    }
    out += c;
  }
  return out;
}

bool startsWith(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }

/// The references "#n" in a body, in order (outside strings).
std::vector<long> references(const std::string& body) {
  std::vector<long> refs;
  renumber(body, [&](long id) {
    refs.push_back(id);
    return id;
  });
  return refs;
}

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "''";
    else if (c == '\\')
      out += "\\\\";
    else if (static_cast<unsigned char>(c) >= 32 && static_cast<unsigned char>(c) < 127)
      out += c;
    else
      out += '?';
  }
  return out + "'";
}

/// What the assembly needs of one prototype file.
struct PrototypeRefs {
  long productDefinition = 0;
  long shapeRepresentation = 0;
  long originAxis = 0;
  long context = 0;
};

bool isOriginAxis(long id, const std::map<long, const Entity*>& byId) {
  auto it = byId.find(id);
  if (it == byId.end() || !startsWith(it->second->body, "AXIS2_PLACEMENT_3D(")) return false;
  const auto refs = references(it->second->body);
  if (refs.size() != 3) return false;
  auto values = [&](long ref) {
    std::vector<double> v;
    auto e = byId.find(ref);
    if (e == byId.end()) return v;
    const std::string& b = e->second->body;
    const size_t p = b.find("(", b.find(",")), q = b.find(")", p);
    if (p == std::string::npos || q == std::string::npos) return v;
    std::string list = b.substr(p + 1, q - p - 1);
    char* cur = list.data();
    while (*cur) {
      char* end = nullptr;
      const double x = std::strtod(cur, &end);
      if (end == cur) break;
      v.push_back(x);
      cur = end;
      while (*cur == ',' || *cur == ' ') ++cur;
    }
    return v;
  };
  const auto p = values(refs[0]), z = values(refs[1]), x = values(refs[2]);
  return p == std::vector<double>{0, 0, 0} && z == std::vector<double>{0, 0, 1} &&
         x == std::vector<double>{1, 0, 0};
}

bool findRefs(const StepText& t, PrototypeRefs& r) {
  std::map<long, const Entity*> byId;
  for (const Entity& e : t.entities) byId[e.id] = &e;
  for (const Entity& e : t.entities) {
    if (!startsWith(e.body, "SHAPE_DEFINITION_REPRESENTATION(")) continue;
    const auto refs = references(e.body);
    if (refs.size() != 2) continue;
    auto pds = byId.find(refs[0]);
    if (pds == byId.end() || !startsWith(pds->second->body, "PRODUCT_DEFINITION_SHAPE(")) continue;
    const auto pdsRefs = references(pds->second->body);
    if (pdsRefs.size() != 1) continue;
    auto pd = byId.find(pdsRefs[0]);
    if (pd == byId.end() || !startsWith(pd->second->body, "PRODUCT_DEFINITION(")) continue;
    auto rep = byId.find(refs[1]);
    if (rep == byId.end()) continue;
    const auto repRefs = references(rep->second->body);
    if (repRefs.size() < 2) continue;
    r.productDefinition = pdsRefs[0];
    r.shapeRepresentation = refs[1];
    r.context = repRefs.back();
    for (size_t k = 0; k + 1 < repRefs.size(); ++k)
      if (isOriginAxis(repRefs[k], byId)) {
        r.originAxis = repRefs[k];
        return true;
      }
  }
  return false;
}

/// Significant digits of the reals written: 12 for the prototypes' geometry (local frames of a
/// few metres: 1e-8 mm, below the files' 2e-7 mm uncertainty), 10 for the placements
/// (structures of 100 m: 1e-5 mm; unit vectors: 1e-10).
constexpr int kPrototypeDigits = 12;
constexpr int kPlacementDigits = 10;

/// Writes "#id=body;" wrapping the body after commas (outside strings) near 76 columns.
void emit(std::string& out, long id, const std::string& body) {
  std::string line = "#" + std::to_string(id) + "=";
  const size_t start = out.size();
  out += line;
  size_t col = line.size();
  bool quoted = false;
  for (char c : body) {
    if (c == '\'') quoted = !quoted;
    out += c;
    ++col;
    if (!quoted && c == ',' && col > 76) {
      out += "\n  ";
      col = 2;
    }
  }
  out += ";\n";
  (void)start;
}

}  // namespace

std::string stepReal(double x, int digits) {
  if (!std::isfinite(x) || x == 0.0) return "0.";
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%.*G", std::clamp(digits, 1, 17), x);
  std::string s = buf;
  const size_t e = s.find('E');
  const std::string mant = e == std::string::npos ? s : s.substr(0, e);
  std::string exp = e == std::string::npos ? "" : s.substr(e);
  std::string m = mant.find('.') == std::string::npos ? mant + "." : mant;
  if (!exp.empty()) {
    // E+05 -> E5 style is allowed too, but keep the sign and drop leading zeros.
    const char sign = exp[1] == '-' ? '-' : '+';
    size_t k = 2;
    while (k + 1 < exp.size() && exp[k] == '0') ++k;
    exp = std::string("E") + (sign == '-' ? "-" : "") + exp.substr(k);
  }
  return m + exp;
}

Result<std::string> assembleStepText(const std::vector<std::string>& texts, const std::string& name,
                                     const std::vector<StepAssemblyInstance>& instances) {
  if (texts.empty()) return Status::internal("assembly: no prototypes");
  std::vector<StepText> files(texts.size());
  std::vector<PrototypeRefs> refs(texts.size());
  for (size_t i = 0; i < texts.size(); ++i) {
    if (!parseStepText(texts[i], files[i]) || files[i].entities.empty())
      return Status::internal("assembly: prototype " + std::to_string(i) + " is not a STEP file");
    if (!findRefs(files[i], refs[i]))
      return Status::internal("assembly: prototype " + std::to_string(i) +
                              " has no placeable product");
  }
  // The application protocol and context of the first file serve every product.
  long appProtocol = 0, appContext = 0;
  for (const Entity& e : files[0].entities) {
    if (startsWith(e.body, "APPLICATION_PROTOCOL_DEFINITION(")) appProtocol = e.id;
    if (startsWith(e.body, "APPLICATION_CONTEXT(")) appContext = e.id;
  }
  if (appProtocol == 0 || appContext == 0)
    return Status::internal("assembly: no application context");

  std::string out;
  out.reserve(texts.size() * 20000 + instances.size() * 560 + 4096);
  // Header: the first file's, with the assembly's name.
  std::string header = files[0].header;
  const size_t fn = header.find("FILE_NAME(");
  if (fn != std::string::npos) {
    const size_t q0 = header.find('\'', fn), q1 = header.find('\'', q0 + 1);
    if (q0 != std::string::npos && q1 != std::string::npos)
      header = header.substr(0, q0) + quote(name) + header.substr(q1 + 1);
  }
  out += "ISO-10303-21;\nHEADER;" + header + "ENDSEC;\nDATA;\n";

  long next = 1;
  std::vector<std::map<long, long>> maps(files.size());
  long globalProtocol = 0, globalContext = 0;
  for (size_t f = 0; f < files.size(); ++f) {
    auto& map = maps[f];
    for (const Entity& e : files[f].entities) {
      if (f > 0 && (startsWith(e.body, "APPLICATION_PROTOCOL_DEFINITION(") ||
                    startsWith(e.body, "APPLICATION_CONTEXT(")))
        continue;
      map[e.id] = next++;
    }
    if (f == 0) {
      globalProtocol = map[appProtocol];
      globalContext = map[appContext];
    } else {
      for (const Entity& e : files[f].entities) {
        if (startsWith(e.body, "APPLICATION_PROTOCOL_DEFINITION(")) map[e.id] = globalProtocol;
        if (startsWith(e.body, "APPLICATION_CONTEXT(")) map[e.id] = globalContext;
      }
    }
    bool bad = false;
    auto lookup = [&](long id) {
      auto it = map.find(id);
      if (it == map.end()) {
        bad = true;
        return id;
      }
      return it->second;
    };
    for (const Entity& e : files[f].entities) {
      if (f > 0 && (startsWith(e.body, "APPLICATION_PROTOCOL_DEFINITION(") ||
                    startsWith(e.body, "APPLICATION_CONTEXT(")))
        continue;
      emit(out, map[e.id], renumber(e.body, lookup, kPrototypeDigits));
    }
    if (bad)
      return Status::internal("assembly: prototype " + std::to_string(f) +
                              " refers to a missing entity");
  }

  // The structure's product.
  const long pdc = next++, pc = next++, prod = next++, pdf = next++, pd = next++, pds = next++;
  const long rep = next++, sdr = next++, cat = next++, origin = next++, o0 = next++, oz = next++,
             ox = next++;
  const long firstInstance = next;
  constexpr int kPerInstance = 9;
  next += kPerInstance * static_cast<long>(instances.size());
  const long ctx = maps[0][refs[0].context];
  emit(out, pdc,
       "PRODUCT_DEFINITION_CONTEXT('part definition',#" + std::to_string(globalContext) +
           ",'design')");
  emit(out, pc, "PRODUCT_CONTEXT('',#" + std::to_string(globalContext) + ",'mechanical')");
  emit(out, prod,
       "PRODUCT(" + quote(name) + "," + quote(name) + ",'',(#" + std::to_string(pc) + "))");
  emit(out, pdf, "PRODUCT_DEFINITION_FORMATION('','',#" + std::to_string(prod) + ")");
  emit(out, pd,
       "PRODUCT_DEFINITION('design','',#" + std::to_string(pdf) + ",#" + std::to_string(pdc) + ")");
  emit(out, pds, "PRODUCT_DEFINITION_SHAPE('','',#" + std::to_string(pd) + ")");
  std::string items = "#" + std::to_string(origin);
  for (size_t k = 0; k < instances.size(); ++k)
    items += ",#" + std::to_string(firstInstance + kPerInstance * static_cast<long>(k));
  emit(out, rep,
       "SHAPE_REPRESENTATION(''," + std::string("(") + items + "),#" + std::to_string(ctx) + ")");
  emit(
      out, sdr,
      "SHAPE_DEFINITION_REPRESENTATION(#" + std::to_string(pds) + ",#" + std::to_string(rep) + ")");
  emit(out, cat, "PRODUCT_RELATED_PRODUCT_CATEGORY('part',$,(#" + std::to_string(prod) + "))");
  emit(out, origin,
       "AXIS2_PLACEMENT_3D('',#" + std::to_string(o0) + ",#" + std::to_string(oz) + ",#" +
           std::to_string(ox) + ")");
  emit(out, o0, "CARTESIAN_POINT('',(0.,0.,0.))");
  emit(out, oz, "DIRECTION('',(0.,0.,1.))");
  emit(out, ox, "DIRECTION('',(1.,0.,0.))");
  for (size_t k = 0; k < instances.size(); ++k) {
    const StepAssemblyInstance& in = instances[k];
    if (in.prototype < 0 || in.prototype >= static_cast<int>(files.size()))
      return Status::internal("assembly: instance " + in.name + " has no prototype");
    const PrototypeRefs& r = refs[in.prototype];
    const auto& map = maps[in.prototype];
    const long b = firstInstance + kPerInstance * static_cast<long>(k);
    const long axis = b, point = b + 1, dz = b + 2, dx = b + 3, idt = b + 4, rr = b + 5,
               nauo = b + 6, ipds = b + 7, cdsr = b + 8;
    const Vec3 z = in.R.col(2), x = in.R.col(0);
    auto triple = [](const Vec3& v) {
      return "(" + stepReal(v.x(), kPlacementDigits) + "," + stepReal(v.y(), kPlacementDigits) +
             "," + stepReal(v.z(), kPlacementDigits) + ")";
    };
    emit(out, axis,
         "AXIS2_PLACEMENT_3D('',#" + std::to_string(point) + ",#" + std::to_string(dz) + ",#" +
             std::to_string(dx) + ")");
    emit(out, point, "CARTESIAN_POINT(''," + triple(in.t) + ")");
    emit(out, dz, "DIRECTION(''," + triple(z) + ")");
    emit(out, dx, "DIRECTION(''," + triple(x) + ")");
    emit(out, idt,
         "ITEM_DEFINED_TRANSFORMATION('','',#" + std::to_string(map.at(r.originAxis)) + ",#" +
             std::to_string(axis) + ")");
    emit(out, rr,
         "(REPRESENTATION_RELATIONSHIP('','',#" + std::to_string(map.at(r.shapeRepresentation)) +
             ",#" + std::to_string(rep) + ")REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION(#" +
             std::to_string(idt) + ")SHAPE_REPRESENTATION_RELATIONSHIP())");
    emit(out, nauo,
         "NEXT_ASSEMBLY_USAGE_OCCURRENCE(" + quote(std::to_string(k + 1)) + "," + quote(in.name) +
             ",'',#" + std::to_string(pd) + ",#" + std::to_string(map.at(r.productDefinition)) +
             ",$)");
    emit(out, ipds, "PRODUCT_DEFINITION_SHAPE('','',#" + std::to_string(nauo) + ")");
    emit(out, cdsr,
         "CONTEXT_DEPENDENT_SHAPE_REPRESENTATION(#" + std::to_string(rr) + ",#" +
             std::to_string(ipds) + ")");
  }
  out += "ENDSEC;\nEND-ISO-10303-21;\n";
  return out;
}

}  // namespace rotpatch
