// Block-averaged statistics of the last window of a series; see stationary.hpp.
#include "analysis/stationary.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace dem {

WindowStats windowStats(const std::vector<double>& t, const std::vector<double>& v, double window, int blocks) {
  if (t.size() != v.size()) throw std::invalid_argument("windowStats: t and v differ in length");
  if (blocks < 2) throw std::invalid_argument("windowStats: blocks must be >= 2");
  if (!(window > 0)) throw std::invalid_argument("windowStats: window must be > 0");
  WindowStats w;
  w.blocks = blocks;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  w.mean = w.sem = w.first_block = w.last_block = w.block_sd = nan;  // until every block has samples
  if (t.empty()) return w;
  w.t_to = t.back();
  w.t_from = w.t_to - window;
  std::vector<double> sum(size_t(blocks), 0.0);
  std::vector<int> cnt(size_t(blocks), 0);
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] < w.t_from || !std::isfinite(v[i])) continue;
    int k = int((t[i] - w.t_from) / window * blocks);
    if (k >= blocks) k = blocks - 1;
    if (k < 0) k = 0;
    sum[size_t(k)] += v[i];
    ++cnt[size_t(k)];
    ++w.samples;
  }
  for (int c : cnt)
    if (c == 0) return w;  // a block without samples: too short a series for this window
  std::vector<double> m(static_cast<size_t>(blocks));
  double mean = 0;
  for (int k = 0; k < blocks; ++k) {
    m[size_t(k)] = sum[size_t(k)] / cnt[size_t(k)];
    mean += m[size_t(k)];
  }
  mean /= blocks;
  double ss = 0;
  for (double x : m) ss += (x - mean) * (x - mean);
  w.mean = mean;
  w.block_sd = std::sqrt(ss / (blocks - 1));
  w.sem = w.block_sd / std::sqrt(double(blocks));
  w.first_block = m.front();
  w.last_block = m.back();
  w.stationary = std::abs(w.last_block - w.first_block) <= 2 * std::sqrt(2.0) * w.block_sd;
  return w;
}

}  // namespace dem
