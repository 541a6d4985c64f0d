#include "parallel/slabs.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace dem {

int Slabs::owner(double c) const {
  const double lo = cut.front(), hi = cut.back(), L = hi - lo;
  if (periodic) {
    c = lo + std::fmod(c - lo, L);
    if (c < lo) c += L;
    if (c >= hi) c = lo;  // fmod rounding at the top edge
  }
  // The last cut at or below c: slab r = [cut[r], cut[r+1]), empty slabs (equal cuts) skipped.
  const auto it = std::upper_bound(cut.begin(), cut.end() - 1, c);
  const int r = int(it - cut.begin()) - 1;
  return std::clamp(r, 0, ranks() - 1);
}

double Slabs::distance(double c, int r) const {
  const double a = cut[size_t(r)], b = cut[size_t(r) + 1];
  auto gap = [&](double y) { return y < a ? a - y : (y >= b ? y - b : 0.0); };
  if (!periodic) return gap(c);
  const double L = length();
  return std::min({gap(c), gap(c - L), gap(c + L)});
}

std::vector<int> Slabs::ghostRanks(double c, double halo) const {
  std::vector<int> out;
  const int own = owner(c);
  for (int r = 0; r < ranks(); ++r)
    if (r != own && cut[size_t(r) + 1] > cut[size_t(r)] && distance(c, r) < halo) out.push_back(r);
  return out;
}

Slabs weightedSlabs(const std::vector<double>& coord, const std::vector<double>& weight, int ranks, int axis,
                    double lo, double hi, bool periodic) {
  if (ranks < 1) throw std::invalid_argument("weightedSlabs: ranks = " + std::to_string(ranks) + ", need >= 1");
  if (!(hi > lo)) throw std::invalid_argument("weightedSlabs: the axis [lo, hi) is empty");
  if (axis < 0 || axis > 2) throw std::invalid_argument("weightedSlabs: axis " + std::to_string(axis) + " is not 0, 1 or 2");
  if (!weight.empty() && weight.size() != coord.size())
    throw std::invalid_argument("weightedSlabs: " + std::to_string(weight.size()) + " weights for " +
                                std::to_string(coord.size()) + " coordinates");
  Slabs s;
  s.axis = axis;
  s.periodic = periodic;
  s.cut.assign(size_t(ranks) + 1, lo);
  s.cut.back() = hi;
  std::vector<size_t> order(coord.size());
  std::iota(order.begin(), order.end(), size_t(0));
  auto at = [&](size_t i) { return std::clamp(coord[i], lo, hi); };
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return at(a) < at(b); });
  double total = 0;
  for (size_t i = 0; i < coord.size(); ++i) {
    const double w = weight.empty() ? 1.0 : weight[i];
    if (!(w >= 0) || !std::isfinite(w))
      throw std::invalid_argument("weightedSlabs: weight " + std::to_string(i) + " is " + std::to_string(w));
    total += w;
  }
  if (total <= 0) {  // nothing to share: equal widths
    for (int k = 1; k < ranks; ++k) s.cut[size_t(k)] = lo + (hi - lo) * k / ranks;
    return s;
  }
  // Walk the sorted coordinates; cut k goes at the first coordinate where the running weight
  // reaches k/ranks of the total (so the slab below holds at most about its share).
  double run = 0;
  int k = 1;
  for (size_t q = 0; q < order.size() && k < ranks; ++q) {
    const size_t i = order[q];
    while (k < ranks && run >= total * k / ranks) s.cut[size_t(k++)] = at(i);
    run += weight.empty() ? 1.0 : weight[i];
  }
  for (; k < ranks; ++k) s.cut[size_t(k)] = hi;  // the rest of the weight sits at the top: empty slabs
  return s;
}

}  // namespace dem
