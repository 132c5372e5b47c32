#include "fabrication/rows.h"

#include <algorithm>
#include <map>
#include <set>

namespace rotpatch::fabrication {

namespace {

std::string rowName(int patch, int row) {
  return "row_" + std::to_string(patch) + "_" + std::to_string(row);
}

}  // namespace

Result<RowStructure> buildRowStructure(const QuadTopology& topo, const FabricationInput& input) {
  const int nF = static_cast<int>(topo.faces.size());
  const int nV = topo.numVertices;
  RowStructure rs;
  rs.faceStrip.assign(nF, -1);
  rs.facePosition.assign(nF, -1);
  rs.nextFace.assign(nF, -1);
  rs.sigma.assign(nV, -1);
  rs.vertexPatch.assign(nV, -1);
  rs.vertexRow.assign(nV, -1);
  rs.faceShifts.assign(nF, false);
  rs.vertexShifts.assign(nV, false);
  if (input.facePatch.empty()) return rs;

  std::map<std::pair<int, int>, std::vector<int>> groups;
  for (int f = 0; f < nF; ++f)
    if (input.facePatch[f] >= 0 && input.faceRow[f] >= 0)
      groups[{input.facePatch[f], input.faceRow[f]}].push_back(f);
  auto sameGroup = [&](int f, int g) {
    return g >= 0 && input.facePatch[g] == input.facePatch[f] &&
           input.faceRow[g] == input.faceRow[f];
  };
  std::vector<int> leftEdge(nF, -1);  // corner index k: edge k runs along the left side
  for (const auto& [key, faces] : groups) {
    const std::string name = input.name + ": " + rowName(key.first, key.second);
    for (int f : faces)
      if (topo.faces[f].size() != 4)
        return Status::invalidInput(name + " has a face with " +
                                    std::to_string(topo.faces[f].size()) + " corners");
    // Strip neighbours across opposite edges.
    std::map<int, std::vector<int>> nbrEdges;
    for (int f : faces) {
      for (int k = 0; k < 4; ++k)
        if (sameGroup(f, topo.faceAcross(f, k))) nbrEdges[f].push_back(k);
      const auto& ks = nbrEdges[f];
      if (ks.size() > 2 || (ks.size() == 2 && (ks[0] + 2) % 4 != ks[1]))
        return Status::invalidInput(name + " is not a strip of faces (face " + std::to_string(f) +
                                    ")");
    }
    std::set<int> todo(faces.begin(), faces.end());
    while (!todo.empty()) {
      int start = *todo.begin();
      for (int f : todo)
        if (nbrEdges[f].size() < 2) {
          start = f;
          break;
        }
      FaceStrip strip;
      strip.patch = key.first;
      strip.row = key.second;
      strip.closed = nbrEdges[start].size() == 2;
      // Walk: the first step leaves start across its "right" edge.
      std::vector<int> order{start};
      std::vector<int> left{-1};
      int cur = start, from = -1;
      todo.erase(start);
      while (true) {
        int next = -1, edgeK = -1;
        for (int k : nbrEdges[cur]) {
          const int g = topo.faceAcross(cur, k);
          if (g != from && (todo.count(g) || (strip.closed && g == start && order.size() > 2))) {
            next = g;
            edgeK = k;
            break;
          }
        }
        if (next < 0 || next == start) break;
        // Left edge of next: the edge shared with cur.
        int kNext = -1;
        for (int k = 0; k < 4; ++k)
          if (topo.faceAcross(next, k) == cur) kNext = k;
        if (left.back() < 0) left.back() = (edgeK + 2) % 4;
        order.push_back(next);
        left.push_back(kNext);
        todo.erase(next);
        from = cur;
        cur = next;
      }
      if (left.back() < 0) left.back() = 0;  // a single face: decided by the stacking below
      // Stacking: with left edge kl, the bottom edge is kl + 1 and the top edge kl + 3; the row
      // above must lie across the top edges.
      auto evidence = [&](const std::vector<int>& ord, const std::vector<int>& lft) {
        int plus = 0, minus = 0;
        for (size_t i = 0; i < ord.size(); ++i) {
          const int f = ord[i];
          const int kb = (lft[i] + 1) % 4, kt = (lft[i] + 3) % 4;
          for (int side = 0; side < 2; ++side) {
            const int g = topo.faceAcross(f, side ? kt : kb);
            if (g < 0 || input.facePatch[g] != key.first) continue;
            const int dr = input.faceRow[g] - key.second;
            if (dr == (side ? 1 : -1)) ++plus;
            if (dr == (side ? -1 : 1)) ++minus;
          }
        }
        return std::make_pair(plus, minus);
      };
      auto [plus, minus] = evidence(order, left);
      if (plus > 0 && minus > 0)
        return Status::invalidInput(name + ": the rows of patch " + std::to_string(key.first) +
                                    " do not stack consistently");
      if (minus > 0) {
        std::reverse(order.begin(), order.end());
        std::reverse(left.begin(), left.end());
        for (auto& k : left) k = (k + 2) % 4;  // left and right swap
      }
      for (size_t i = 0; i < order.size(); ++i) {
        rs.faceStrip[order[i]] = static_cast<int>(rs.strips.size());
        rs.facePosition[order[i]] = static_cast<int>(i);
        leftEdge[order[i]] = left[i];
        if (i + 1 < order.size()) rs.nextFace[order[i]] = order[i + 1];
      }
      if (strip.closed && order.size() > 2) rs.nextFace[order.back()] = order.front();
      strip.faces = std::move(order);
      rs.strips.push_back(std::move(strip));
    }
  }
  // Shift of the vertices and vertex rows.
  std::vector<bool> sigmaConflict(nV, false), rowConflict(nV, false);
  auto assignSigma = [&](int a, int b) {
    if (rs.sigma[a] >= 0 && rs.sigma[a] != b) sigmaConflict[a] = true;
    rs.sigma[a] = b;
  };
  auto assignRow = [&](int v, int patch, int row) {
    if (rs.vertexPatch[v] >= 0 && (rs.vertexPatch[v] != patch || rs.vertexRow[v] != row))
      rowConflict[v] = true;
    rs.vertexPatch[v] = patch;
    rs.vertexRow[v] = row;
  };
  for (const auto& strip : rs.strips) {
    const bool shifts = strip.faces.size() > 1;
    for (int f : strip.faces) {
      const auto& c = topo.faces[f];
      const int kb = (leftEdge[f] + 1) % 4;
      const int lb = c[kb], rb = c[(kb + 1) % 4], rt = c[(kb + 2) % 4], lt = c[(kb + 3) % 4];
      if (shifts) {
        assignSigma(lb, rb);
        assignSigma(lt, rt);
      }
      assignRow(lb, strip.patch, strip.row);
      assignRow(rb, strip.patch, strip.row);
      assignRow(rt, strip.patch, strip.row + 1);
      assignRow(lt, strip.patch, strip.row + 1);
    }
  }
  for (int v = 0; v < nV; ++v) {
    if (sigmaConflict[v]) rs.sigma[v] = -1;
    if (rowConflict[v]) rs.vertexPatch[v] = rs.vertexRow[v] = -1;
  }
  for (int f = 0; f < nF; ++f) {
    const int g = rs.nextFace[f];
    if (g < 0) continue;
    const auto& a = topo.faces[f];
    const auto& b = topo.faces[g];
    for (int s = 0; s < 4 && !rs.faceShifts[f]; ++s) {
      bool ok = true;
      for (int q = 0; q < 4 && ok; ++q) ok = rs.sigma[a[q]] == b[(q + s) % 4];
      rs.faceShifts[f] = ok;
    }
  }
  for (int v = 0; v < nV; ++v) {
    const int w = rs.sigma[v];
    if (w < 0 || topo.boundary[v] != topo.boundary[w]) continue;
    bool ok = !topo.vertexFaces[v].empty();
    int patch = -1;
    std::vector<int> image;
    for (int f : topo.vertexFaces[v]) {
      if (rs.faceStrip[f] < 0 || !rs.faceShifts[f]) {
        ok = false;
        break;
      }
      const int p = rs.strips[rs.faceStrip[f]].patch;
      if (patch >= 0 && p != patch) ok = false;
      patch = p;
      image.push_back(rs.nextFace[f]);
    }
    if (!ok) continue;
    std::sort(image.begin(), image.end());
    rs.vertexShifts[v] = image == topo.vertexFaces[w];
  }
  return rs;
}

}  // namespace rotpatch::fabrication
