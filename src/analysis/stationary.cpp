// Block-averaged statistics of the last window of a series; see stationary.hpp.
#include "analysis/stationary.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace dem {

WindowStats windowStats(const std::vector<double>& t, const std::vector<double>& v, double window, int blocks) {
  if (t.size() != v.size()) throw std::invalid_argument("windowStats: t and v differ in length");
  if (blocks < 3) throw std::invalid_argument("windowStats: blocks must be >= 3 (a line and its scatter)");
  if (!(window > 0)) throw std::invalid_argument("windowStats: window must be > 0");
  WindowStats w;
  w.blocks = blocks;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  w.mean = w.sem = w.first_block = w.last_block = w.block_sd = w.drift = w.drift_se = nan;  // until every block has samples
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
  // Trend: least-squares line through the block means at the block centres c_k.
  double sxx = 0, sxy = 0;
  const double cbar = 0.5 * (blocks - 1);  // centres in units of a block
  for (int k = 0; k < blocks; ++k) {
    sxx += (k - cbar) * (k - cbar);
    sxy += (k - cbar) * (m[size_t(k)] - mean);
  }
  const double slope = sxy / sxx;  // per block
  double rss = 0;
  for (int k = 0; k < blocks; ++k) {
    const double e = m[size_t(k)] - mean - slope * (k - cbar);
    rss += e * e;
  }
  const double resid_sd = blocks > 2 ? std::sqrt(rss / (blocks - 2)) : w.block_sd;
  w.drift = slope * blocks;  // over the whole window
  w.drift_se = resid_sd / std::sqrt(sxx) * blocks;
  w.stationary = std::abs(w.drift) <= 2 * w.drift_se;
  return w;
}

}  // namespace dem
