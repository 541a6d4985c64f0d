// The asymptotic state of a time series (host only): is it stationary, and what is its mean with an
// honest uncertainty? Used for the tumbler's intensity of segregation (summary.json) and the studies.
//
// Window: the samples with t >= t_end - window (the last `window` units of t, e.g. revolutions).
// Block averaging (Flyvbjerg & Petersen, J. Chem. Phys. 91 (1989) 461): the window is cut into
// `blocks` equal spans of t; the block means m_k are treated as independent when each block is
// longer than the series' correlation time (for a tumbler, keep blocks >= 1/2 revolution). Then
//     mean = (1/B) sum m_k,   stderr = sd(m_k) / sqrt(B),   sd with B - 1.
// Stationary (a trend inside its noise): a least-squares line through the block means (at the block
// centres) gives the drift over the window, and the scatter of the block means about that line
// (B - 2 degrees of freedom) its standard error; stationary when |drift| <= 2 drift_se. (A test on
// the raw block spread would pass any pure ramp: the ramp inflates the spread it is judged by.)
#pragma once
#include <vector>

namespace dem {

struct WindowStats {
  double mean = 0, sem = 0;       ///< block-averaged mean and its standard error
  double first_block = 0, last_block = 0, block_sd = 0;
  double drift = 0, drift_se = 0; ///< fitted change of the block means over the window, its standard error
  double t_from = 0, t_to = 0;    ///< the window
  int samples = 0, blocks = 0;
  bool stationary = false;        ///< the trend test above (false when there are too few samples)
};

/// `t` ascending, `v` the values (non-finite ones skipped). Throws std::invalid_argument for
/// blocks < 3, window <= 0 or mismatched lengths; returns stationary = false with samples < 2 blocks.
WindowStats windowStats(const std::vector<double>& t, const std::vector<double>& v, double window, int blocks = 8);

}  // namespace dem
