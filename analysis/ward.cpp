#include "analysis/ward.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace cslens::analysis {

namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  }
};

}  // namespace

WardTree ward_tree(const Points& x) {
  const int N = static_cast<int>(x.rows());
  if (N < 1) throw std::invalid_argument("Ward: no points");
  Points c = x;                    // (N, D) centroid of the cluster held in slot i
  std::vector<int> size(N, 1);     // (N) 0 once merged away
  std::vector<int> active(N);      // slots still alive
  std::iota(active.begin(), active.end(), 0);
  // Merge cost between slots p and q: dSSE = |p||q| / (|p| + |q|) ||c_p - c_q||^2.
  auto cost = [&](int p, int q) {
    double w = double(size[p]) * size[q] / double(size[p] + size[q]);
    return w * (c.row(p) - c.row(q)).squaredNorm();
  };
  struct Raw { int p, q; double dsse; int size; };
  std::vector<Raw> raw;
  raw.reserve(N > 0 ? N - 1 : 0);
  std::vector<int> chain;
  while (active.size() > 1) {
    if (chain.empty()) chain.push_back(active.front());
    for (;;) {
      const int top = chain.back();
      const int prev = chain.size() > 1 ? chain[chain.size() - 2] : -1;
      // Nearest active neighbour of top; ties prefer the previous chain element (so the chain ends).
      int best = prev;
      double bd = prev >= 0 ? cost(top, prev) : std::numeric_limits<double>::infinity();
      for (int s : active) {
        if (s == top || s == prev) continue;
        double d = cost(top, s);
        if (d < bd) bd = d, best = s;
      }
      if (best == prev) {  // reciprocal nearest neighbours: merge them into slot min(top, prev)
        chain.pop_back();
        chain.pop_back();
        int keep = std::min(top, prev), gone = std::max(top, prev);
        raw.push_back({top, prev, bd, size[top] + size[prev]});
        c.row(keep) = (size[keep] * c.row(keep) + size[gone] * c.row(gone)) / double(size[keep] + size[gone]);
        size[keep] += size[gone];
        size[gone] = 0;
        active.erase(std::find(active.begin(), active.end(), gone));
        // Record which slot now carries the merged cluster, for relabelling below.
        raw.back().p = keep;
        raw.back().q = gone;
        break;
      }
      chain.push_back(best);
    }
  }
  // Sort by height (stable), then name clusters as scipy: point ids < N, row i makes N + i.
  std::stable_sort(raw.begin(), raw.end(), [](const Raw& u, const Raw& v) { return u.dsse < v.dsse; });
  WardTree t;
  t.n = N;
  UnionFind uf(N);
  std::vector<int> id_of_root(N);  // current cluster id of each union-find root
  std::iota(id_of_root.begin(), id_of_root.end(), 0);
  // A merge recorded on slots (keep, gone) joins the clusters that contain those slots' points.
  for (size_t i = 0; i < raw.size(); ++i) {
    int rp = uf.find(raw[i].p), rq = uf.find(raw[i].q);
    int ia = id_of_root[rp], ib = id_of_root[rq];
    t.merges.push_back({std::min(ia, ib), std::max(ia, ib), std::sqrt(2.0 * std::max(raw[i].dsse, 0.0)), raw[i].size});
    uf.parent[rq] = rp;
    id_of_root[rp] = N + static_cast<int>(i);
  }
  return t;
}

std::vector<int> WardTree::cut(int k) const {
  if (k < 1 || k > n)
    throw std::invalid_argument("Ward: k = " + std::to_string(k) + " clusters asked for " + std::to_string(n) +
                                " points");
  UnionFind uf(n);
  std::vector<int> rep(2 * n);  // a point inside each cluster id
  std::iota(rep.begin(), rep.begin() + n, 0);
  for (int i = 0; i < n - k; ++i) {
    const Merge& m = merges[i];
    int ra = uf.find(rep[m.a]), rb = uf.find(rep[m.b]);
    uf.parent[rb] = ra;
    rep[n + i] = ra;
  }
  std::vector<int> label(n), root_label(n, -1);
  int next = 0;
  for (int i = 0; i < n; ++i) {
    int r = uf.find(i);
    if (root_label[r] < 0) root_label[r] = next++;
    label[i] = root_label[r];
  }
  return label;
}

}  // namespace cslens::analysis
