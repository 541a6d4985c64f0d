// Cairo figures; see images.hpp.
#include "output/images.hpp"

#include <cairo.h>

#include "output/cairo_canvas.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <tuple>

namespace dem {

namespace {

using figure::Canvas;
using figure::drawText;
using figure::setColour;

template <class Real>
void drawDrum(const std::string& path, double drum_radius, int n, const double* xyz, const Real* radius,
              const int* species, const std::string& title, double cx, double cy, int size) {
  if (!(drum_radius > 0)) throw std::invalid_argument("drawDrumCrossSection: drum_radius must be > 0");
  if (n < 0 || size < 64) throw std::invalid_argument("drawDrumCrossSection: n < 0 or size < 64");
  if (n > 0 && (!xyz || !radius || !species)) throw std::invalid_argument("drawDrumCrossSection: null array");
  Canvas canvas(size, size);
  cairo_t* cr = canvas.cr.get();
  const double title_px = 0.05 * size;
  const double scale = (size - 2.0 * title_px) / (2.0 * drum_radius);  // pixels per metre, both axes
  const double ox = 0.5 * size, oy = 0.5 * size + 0.5 * title_px;
  auto px = [&](double x) { return ox + (x - cx) * scale; };
  auto py = [&](double y) { return oy - (y - cy) * scale; };  // y up

  cairo_arc(cr, ox, oy, drum_radius * scale, 0, 2 * M_PI);  // drum interior
  cairo_set_source_rgb(cr, 0.94, 0.94, 0.94);
  cairo_fill(cr);

  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return xyz[3 * a + 2] < xyz[3 * b + 2]; });
  double zmin = n ? xyz[3 * order.front() + 2] : 0, zmax = n ? xyz[3 * order.back() + 2] : 0;
  for (int i : order) {
    const double depth = zmax > zmin ? (zmax - xyz[3 * i + 2]) / (zmax - zmin) : 0.0;
    const double shade = 1.0 - 0.35 * depth;
    const double r_px = double(radius[i]) * scale;
    const auto c = speciesColour(species[i]);
    cairo_new_path(cr);
    cairo_arc(cr, px(xyz[3 * i]), py(xyz[3 * i + 1]), r_px, 0, 2 * M_PI);
    setColour(cr, c, shade);
    if (r_px >= 2.0) {
      cairo_fill_preserve(cr);
      setColour(cr, c, 0.45 * shade);
      cairo_set_line_width(cr, std::clamp(0.12 * r_px, 0.5, 1.5));
      cairo_stroke(cr);
    } else {
      cairo_fill(cr);
    }
  }
  cairo_new_path(cr);
  cairo_arc(cr, ox, oy, drum_radius * scale, 0, 2 * M_PI);  // drum wall
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_set_line_width(cr, std::max(2.0, 0.005 * size));
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  drawText(cr, title, 0.5 * size, 0.25 * title_px, 0.5, 0.0, 0.6 * title_px);
  canvas.save(path);
}

double niceNumber(double x, bool round) {
  const double e = std::floor(std::log10(x));
  const double f = x / std::pow(10.0, e);
  double nf;
  if (round) nf = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
  else nf = f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10;
  return nf * std::pow(10.0, e);
}

std::string linearLabel(double v, double step) {
  char buf[32];
  const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
  if (std::abs(v) < 1e6 && decimals <= 6) std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  else std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string logLabel(double v) {
  char buf[32];
  const double k = std::log10(v);
  if (std::abs(k - std::round(k)) > 1e-9 || (k >= -2 && k <= 3)) std::snprintf(buf, sizeof buf, "%g", v);
  else std::snprintf(buf, sizeof buf, "1e%d", static_cast<int>(std::round(k)));
  return buf;
}

}  // namespace

std::array<double, 3> speciesColour(int s) {
  static const std::array<double, 3> palette[] = {
      {0x1f / 255.0, 0x5f / 255.0, 0xbf / 255.0}, {0xf2 / 255.0, 0x8c / 255.0, 0x1e / 255.0},
      {0x2c / 255.0, 0xa0 / 255.0, 0x2c / 255.0}, {0xd6 / 255.0, 0x27 / 255.0, 0x28 / 255.0},
      {0x94 / 255.0, 0x67 / 255.0, 0xbd / 255.0}, {0x7f / 255.0, 0x7f / 255.0, 0x7f / 255.0}};
  const int m = static_cast<int>(sizeof palette / sizeof palette[0]);
  return palette[((s % m) + m) % m];
}

void drawDrumCrossSection(const std::string& path, double drum_radius, int n, const double* xyz,
                          const double* radius, const int* species, const std::string& title, double cx,
                          double cy, int size) {
  drawDrum(path, drum_radius, n, xyz, radius, species, title, cx, cy, size);
}
void drawDrumCrossSection(const std::string& path, double drum_radius, int n, const double* xyz,
                          const float* radius, const int* species, const std::string& title, double cx,
                          double cy, int size) {
  drawDrum(path, drum_radius, n, xyz, radius, species, title, cx, cy, size);
}

AxisTicks niceLinearTicks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) throw std::invalid_argument("niceLinearTicks: non-finite range");
  if (hi < lo) std::swap(lo, hi);
  if (hi == lo) {  // a flat curve still gets an axis around it
    const double pad = lo == 0 ? 1.0 : 0.1 * std::abs(lo);
    lo -= pad, hi += pad;
  }
  target = std::max(target, 2);
  const double step = niceNumber(niceNumber(hi - lo, false) / (target - 1), true);
  AxisTicks t;
  t.lo = std::floor(lo / step) * step;
  t.hi = std::ceil(hi / step) * step;
  const int count = static_cast<int>(std::round((t.hi - t.lo) / step));
  for (int i = 0; i <= count; ++i) {
    double v = t.lo + i * step;
    if (std::abs(v) < 1e-9 * step) v = 0;  // print 0, not 1.4e-17
    t.values.push_back(v);
  }
  return t;
}

AxisTicks niceLogTicks(double lo, double hi, int target) {
  if (!(lo > 0) || !(hi > 0) || !std::isfinite(lo) || !std::isfinite(hi))
    throw std::invalid_argument("niceLogTicks: range must be finite and > 0");
  if (hi < lo) std::swap(lo, hi);
  int dlo = static_cast<int>(std::floor(std::log10(lo) + 1e-12));
  int dhi = static_cast<int>(std::ceil(std::log10(hi) - 1e-12));
  if (dhi <= dlo) dhi = dlo + 1;
  const int stride = std::max(1, (dhi - dlo + target - 1) / std::max(target, 1));
  dhi = dlo + ((dhi - dlo + stride - 1) / stride) * stride;
  AxisTicks t;
  t.lo = std::pow(10.0, dlo);
  t.hi = std::pow(10.0, dhi);
  for (int d = dlo; d <= dhi; d += stride) {
    t.values.push_back(std::pow(10.0, d));
    if (dhi - dlo <= 2 && d < dhi)
      for (double m : {2.0, 5.0}) t.values.push_back(m * std::pow(10.0, d));
  }
  std::sort(t.values.begin(), t.values.end());
  return t;
}

void plotSeries(const std::string& path, const std::string& title, const std::string& x_label,
                const std::string& y_label, const std::vector<PlotSeries>& series, const PlotOptions& opt) {
  if (opt.width < 200 || opt.height < 150) throw std::invalid_argument("plotSeries: image too small");
  // Validate and find the data range (finite points only).
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (const auto& s : series) {
    if (s.x.size() != s.y.size())
      throw std::invalid_argument("plotSeries: series '" + s.name + "' has " + std::to_string(s.x.size()) +
                                  " x values but " + std::to_string(s.y.size()) + " y values");
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const double x = s.x[i], y = s.y[i];
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      for (auto [is_log, v, axis] : {std::tuple{opt.log_x, x, "x"}, std::tuple{opt.log_y, y, "y"}})
        if (is_log && v <= 0)
          throw std::invalid_argument("plotSeries: series '" + s.name + "' has " + axis + " = " +
                                      std::to_string(v) + " <= 0 on a logarithmic " + axis + " axis");
      xmin = std::min(xmin, x), xmax = std::max(xmax, x), ymin = std::min(ymin, y), ymax = std::max(ymax, y);
    }
  }
  if (xmin > xmax) xmin = opt.log_x ? 1 : 0, xmax = opt.log_x ? 10 : 1;  // nothing to plot
  if (ymin > ymax) ymin = opt.log_y ? 1 : 0, ymax = opt.log_y ? 10 : 1;
  const AxisTicks tx = opt.log_x ? niceLogTicks(xmin, xmax) : niceLinearTicks(xmin, xmax);
  const AxisTicks ty = opt.log_y ? niceLogTicks(ymin, ymax) : niceLinearTicks(ymin, ymax);

  Canvas canvas(opt.width, opt.height);
  cairo_t* cr = canvas.cr.get();
  const double left = 90, right = opt.width - 30.0, top = 50, bottom = opt.height - 70.0;
  auto axisFraction = [](double v, const AxisTicks& t, bool log) {
    return log ? (std::log10(v) - std::log10(t.lo)) / (std::log10(t.hi) - std::log10(t.lo)) : (v - t.lo) / (t.hi - t.lo);
  };
  auto px = [&](double x) { return left + (right - left) * axisFraction(x, tx, opt.log_x); };
  auto py = [&](double y) { return bottom - (bottom - top) * axisFraction(y, ty, opt.log_y); };

  // Grid, ticks and tick labels.
  const double xstep = tx.values.size() > 1 ? tx.values[1] - tx.values[0] : 1;
  const double ystep = ty.values.size() > 1 ? ty.values[1] - ty.values[0] : 1;
  cairo_set_line_width(cr, 1.0);
  for (double v : tx.values) {
    const double X = std::round(px(v)) + 0.5;
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, X, top), cairo_line_to(cr, X, bottom), cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, X, bottom), cairo_line_to(cr, X, bottom + 6), cairo_stroke(cr);
    drawText(cr, opt.log_x ? logLabel(v) : linearLabel(v, xstep), X, bottom + 10, 0.5, 0.0, 13);
  }
  for (double v : ty.values) {
    const double Y = std::round(py(v)) + 0.5;
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, left, Y), cairo_line_to(cr, right, Y), cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, left - 6, Y), cairo_line_to(cr, left, Y), cairo_stroke(cr);
    drawText(cr, opt.log_y ? logLabel(v) : linearLabel(v, ystep), left - 10, Y, 1.0, 0.5, 13);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, left + 0.5, top + 0.5, right - left, bottom - top);
  cairo_stroke(cr);
  drawText(cr, title, 0.5 * (left + right), 15, 0.5, 0.0, 18);
  drawText(cr, x_label, 0.5 * (left + right), opt.height - 12.0, 0.5, 1.0, 15);
  drawText(cr, y_label, 18, 0.5 * (top + bottom), 0.5, 0.0, 15, -M_PI / 2);

  // Curves (clipped to the frame), then markers.
  auto marker = [&](int kind, double X, double Y) {
    const double r = 4.0;
    cairo_new_path(cr);
    switch (kind % 4) {
      case 0: cairo_arc(cr, X, Y, r, 0, 2 * M_PI); break;
      case 1: cairo_rectangle(cr, X - r, Y - r, 2 * r, 2 * r); break;
      case 2: cairo_move_to(cr, X, Y - 1.2 * r), cairo_line_to(cr, X + r, Y + 0.8 * r), cairo_line_to(cr, X - r, Y + 0.8 * r), cairo_close_path(cr); break;
      default: cairo_move_to(cr, X, Y - 1.3 * r), cairo_line_to(cr, X + 1.3 * r, Y), cairo_line_to(cr, X, Y + 1.3 * r), cairo_line_to(cr, X - 1.3 * r, Y), cairo_close_path(cr);
    }
    cairo_fill(cr);
  };
  static const std::array<double, 3> colours[] = {{0.12, 0.47, 0.71}, {1.0, 0.5, 0.05}, {0.17, 0.63, 0.17},
                                                  {0.84, 0.15, 0.16}, {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29},
                                                  {0.89, 0.47, 0.76}, {0.5, 0.5, 0.5}};
  cairo_save(cr);
  cairo_rectangle(cr, left, top, right - left, bottom - top);
  cairo_clip(cr);
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    setColour(cr, colours[k % 8]);
    cairo_set_line_width(cr, 2.0);
    bool pen_down = false;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const bool ok = std::isfinite(s.x[i]) && std::isfinite(s.y[i]);
      if (!ok) { pen_down = false; continue; }
      if (opt.lines) {
        if (pen_down) cairo_line_to(cr, px(s.x[i]), py(s.y[i]));
        else cairo_move_to(cr, px(s.x[i]), py(s.y[i]));
      }
      pen_down = true;
    }
    if (opt.lines) cairo_stroke(cr);
  }
  cairo_restore(cr);
  // Markers unclipped: every point lies inside the rounded-out range, and a marker on the frame
  // edge should be whole.
  for (std::size_t k = 0; k < series.size() && opt.markers; ++k) {
    setColour(cr, colours[k % 8]);
    const auto& s = series[k];
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) marker(static_cast<int>(k), px(s.x[i]), py(s.y[i]));
  }

  // Legend in the top-right corner of the frame; a series without a name (a reference line) has none.
  std::size_t named = 0;
  for (const auto& s : series) named += s.name.empty() ? 0 : 1;
  if (named > 0) {
    const double row = 20, box_w = 190, box_h = row * named + 10;
    const double bx = right - box_w - 10, by = top + 10;
    cairo_rectangle(cr, bx, by, box_w, box_h);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    for (std::size_t k = 0, line = 0; k < series.size(); ++k) {
      if (series[k].name.empty()) continue;
      const double Y = by + 15 + row * double(line++);
      setColour(cr, colours[k % 8]);
      if (opt.lines) { cairo_set_line_width(cr, 2.0); cairo_move_to(cr, bx + 8, Y), cairo_line_to(cr, bx + 38, Y), cairo_stroke(cr); }
      if (opt.markers) marker(static_cast<int>(k), bx + 23, Y);
      cairo_set_source_rgb(cr, 0, 0, 0);
      drawText(cr, series[k].name, bx + 46, Y, 0.0, 0.5, 13);
    }
  }
  canvas.save(path);
}

}  // namespace dem
