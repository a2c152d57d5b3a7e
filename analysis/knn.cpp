#include "analysis/knn.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <stdexcept>
#include <string>

#include "analysis/parallel.hpp"

namespace cslens::analysis {

namespace {
constexpr int kLeaf = 16;
using Cand = std::pair<double, int>;  // (squared distance, index); max-heap keeps the worst on top
}  // namespace

KdTree::KdTree(const Points& data) : x_(data), order_(data.rows()) {
  std::iota(order_.begin(), order_.end(), 0);
  nodes_.reserve(2 * (data.rows() / kLeaf + 1));
  if (data.rows() > 0) build(0, static_cast<int>(data.rows()));
}

int KdTree::build(int begin, int end) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back(Node{begin, end});
  if (end - begin <= kLeaf) return id;
  const Eigen::Index D = x_.cols();
  int dim = 0;
  double spread = -1;
  for (Eigen::Index c = 0; c < D; ++c) {
    double lo = x_(order_[begin], c), hi = lo;
    for (int i = begin + 1; i < end; ++i) lo = std::min(lo, x_(order_[i], c)), hi = std::max(hi, x_(order_[i], c));
    if (hi - lo > spread) spread = hi - lo, dim = static_cast<int>(c);
  }
  if (spread <= 0) return id;  // all points equal: keep as a leaf
  const int mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](int a, int b) { return x_(a, dim) < x_(b, dim); });
  const double split = x_(order_[mid], dim);
  int l = build(begin, mid);
  int r = build(mid, end);
  nodes_[id].dim = dim;
  nodes_[id].split = split;
  nodes_[id].left = l;
  nodes_[id].right = r;
  return id;
}

void KdTree::query(const double* q, int k, int exclude, int* idx, double* dist) const {
  const Eigen::Index D = x_.cols();
  std::priority_queue<Cand> heap;  // the k best so far
  auto visit = [&](auto&& self, int n) -> void {
    const Node& nd = nodes_[n];
    if (nd.dim < 0) {
      for (int i = nd.begin; i < nd.end; ++i) {
        const int j = order_[i];
        if (j == exclude) continue;
        const double* xj = x_.data() + Eigen::Index(j) * D;
        double d2 = 0;
        for (Eigen::Index c = 0; c < D; ++c) d2 += (q[c] - xj[c]) * (q[c] - xj[c]);
        Cand cand{d2, j};
        if (int(heap.size()) < k) heap.push(cand);
        else if (cand < heap.top()) heap.pop(), heap.push(cand);
      }
      return;
    }
    const double diff = q[nd.dim] - nd.split;
    const int near = diff < 0 ? nd.left : nd.right, far = diff < 0 ? nd.right : nd.left;
    self(self, near);
    // Points on the far side are at least |diff| away (<= so that distance ties are not lost).
    if (int(heap.size()) < k || diff * diff <= heap.top().first) self(self, far);
  };
  if (!nodes_.empty()) visit(visit, 0);
  const int got = static_cast<int>(heap.size());
  for (int r = got - 1; r >= 0; --r) {
    idx[r] = heap.top().second;
    dist[r] = std::sqrt(heap.top().first);
    heap.pop();
  }
}

namespace {

void check_k(int k, Eigen::Index available, const char* what) {
  if (k < 1 || k > available)
    throw std::invalid_argument(std::string(what) + ": k = " + std::to_string(k) + " neighbours asked, but " +
                                std::to_string(available) + " candidate points exist");
}

void check_dims(const Points& a, const Points& b) {
  if (a.cols() != b.cols())
    throw std::invalid_argument("nearest neighbours: queries have " + std::to_string(b.cols()) +
                                " dimensions, data " + std::to_string(a.cols()));
}

Neighbours brute(const Points& data, const Points& q, int k, bool self) {
  Neighbours nb;
  nb.k = k;
  nb.index.resize(q.rows() * k);
  nb.dist.resize(q.rows() * k);
  parallel_blocks(q.rows(), 64, [&](size_t, size_t b, size_t e) {
    std::vector<Cand> all;
    for (size_t i = b; i < e; ++i) {
      all.clear();
      for (Eigen::Index j = 0; j < data.rows(); ++j)
        if (!(self && j == Eigen::Index(i))) all.push_back({(q.row(i) - data.row(j)).squaredNorm(), int(j)});
      std::partial_sort(all.begin(), all.begin() + k, all.end());
      for (int r = 0; r < k; ++r) nb.index[i * k + r] = all[r].second, nb.dist[i * k + r] = std::sqrt(all[r].first);
    }
  });
  return nb;
}

Neighbours tree_query(const Points& data, const Points& q, int k, bool self) {
  KdTree tree(data);
  Neighbours nb;
  nb.k = k;
  nb.index.resize(q.rows() * k);
  nb.dist.resize(q.rows() * k);
  parallel_blocks(q.rows(), 256, [&](size_t, size_t b, size_t e) {
    for (size_t i = b; i < e; ++i)
      tree.query(q.data() + i * q.cols(), k, self ? int(i) : -1, nb.index.data() + i * k, nb.dist.data() + i * k);
  });
  return nb;
}

}  // namespace

Neighbours knn(const Points& data, const Points& queries, int k) {
  check_dims(data, queries);
  check_k(k, data.rows(), "nearest neighbours");
  return tree_query(data, queries, k, false);
}
Neighbours knn_brute(const Points& data, const Points& queries, int k) {
  check_dims(data, queries);
  check_k(k, data.rows(), "nearest neighbours");
  return brute(data, queries, k, false);
}
Neighbours knn_self(const Points& data, int k) {
  check_k(k, data.rows() - 1, "nearest neighbours");
  return tree_query(data, data, k, true);
}
Neighbours knn_self_brute(const Points& data, int k) {
  check_k(k, data.rows() - 1, "nearest neighbours");
  return brute(data, data, k, true);
}

}  // namespace cslens::analysis
