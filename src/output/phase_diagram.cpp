// Phase-diagram PNGs; see phase_diagram.hpp.
#include "output/phase_diagram.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "output/cairo_canvas.hpp"

namespace dem {

using figure::Canvas;
using figure::drawText;

namespace {
constexpr double kXmax = 2.0;  // strength-ratio axis (0, 2], as figs. 15 and 23
double cosd(double deg) { return std::cos(deg * M_PI / 180.0); }
}  // namespace

std::vector<PhasePoint> sourceExperiments(phase::Diagram d, double alpha) {
  std::vector<PhasePoint> p;
  auto add = [&](const char* name, double R1, double R2, double t1, double t2, double a) {
    if (std::abs(a - alpha) < 0.02 * alpha) p.push_back({name, R1 / R2, cosd(t1) / cosd(t2)});
  };
  if (d == phase::Diagram::Dynamic) {  // table 4 (shear cell)
    add("7.4b", 0.75, 1.0, 20, 60, 1.0); add("7.4c", 0.75, 1.0, 60, 60, 1.0); add("7.4d", 0.75, 1.0, 60, 20, 1.0);
    add("7.5b", 0.9, 1.0, 20, 60, 1.0); add("7.5c", 0.9, 1.0, 60, 60, 1.0); add("7.5d", 0.9, 1.0, 60, 20, 1.0);
    add("7.6b", 0.5, 1.5, 20, 60, 1.0); add("7.6c", 0.5, 1.5, 60, 60, 1.0); add("7.6d", 0.5, 1.5, 60, 20, 1.0);
  } else {  // table 1 (tumbler), wet systems
    add("6.4b", 0.4, 0.4, 20, 60, 1.0);
    add("6.5d", 0.25, 1.0, 20, 60, 1.0); add("6.5g", 0.25, 1.0, 20, 20, 1.0); add("6.5j", 0.25, 1.0, 60, 20, 1.0);
    add("6.5e", 0.4, 0.75, 20, 60, 1.0); add("6.5h", 0.4, 0.75, 20, 20, 1.0); add("6.5k", 0.4, 0.75, 60, 20, 1.0);
    add("6.5f", 0.75, 1.0, 20, 60, 1.0); add("6.5i/6.8b", 0.75, 1.0, 20, 20, 1.0); add("6.5l", 0.75, 1.0, 60, 20, 1.0);
    add("6.6b/6.8d", 0.9, 1.0, 50, 70, 0.56);
    add("7.6e", 0.5, 1.5, 60, 60, 1.0);
  }
  return p;
}

void drawPhaseDiagram(const std::string& path, phase::Diagram d, double alpha, const std::vector<PhasePoint>& points,
                      const std::string& title, int width, int height) {
  if (!(alpha > 0)) throw std::invalid_argument("drawPhaseDiagram: density ratio alpha must be > 0");
  Canvas canvas(width, height);
  cairo_t* cr = canvas.cr.get();
  const double left = 80, right = 30, top = 62, bottom = 70;
  const double pw = width - left - right, ph = height - top - bottom;
  auto px = [&](double beta) { return left + beta * pw; };
  auto py = [&](double x) { return top + (1.0 - x / kXmax) * ph; };

  // M phase, pixel by pixel from the ratios themselves.
  cairo_set_source_rgb(cr, 0.72, 0.72, 0.72);
  for (int i = 0; i < int(pw); ++i) {
    const double beta = (i + 0.5) / pw;
    for (int j = 0; j < int(ph); ++j) {
      const double x = kXmax * (1.0 - (j + 0.5) / ph);
      if (phase::ratios(d, alpha, beta, x).phase() == phase::Phase::M) cairo_rectangle(cr, left + i, top + j, 1, 1);
    }
  }
  cairo_fill(cr);

  // Dashed contours of max(R1, R2) = 1.5, 2, 3 (marching along beta, bisection in x).
  cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
  cairo_set_line_width(cr, 1.0);
  const double dash[] = {5.0, 4.0};
  cairo_set_dash(cr, dash, 2, 0);
  for (double level : {1.5, 2.0, 3.0}) {
    bool pen = false;
    for (int k = 1; k <= 400; ++k) {
      const double beta = k / 400.0;
      auto f = [&](double x) { const auto r = phase::ratios(d, alpha, beta, x); return std::max(r.r1, r.r2) - level; };
      // the upper branch (x above the M band): max R grows with x there
      const double a0 = std::max(1e-3, phase::mBand(d, alpha, beta).hi);
      double a = a0, b = kXmax;
      if (!(f(a) < 0 && f(b) > 0)) { pen = false; continue; }
      for (int it = 0; it < 50; ++it) { const double m = 0.5 * (a + b); (f(m) > 0 ? b : a) = m; }
      if (pen) cairo_line_to(cr, px(beta), py(0.5 * (a + b)));
      else cairo_move_to(cr, px(beta), py(0.5 * (a + b)));
      pen = true;
    }
    cairo_stroke(cr);
  }
  cairo_set_dash(cr, nullptr, 0, 0);

  // Analytic boundaries of the M band.
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 2.0);
  for (int edge = 0; edge < 2; ++edge) {
    bool pen = false;
    for (int k = 1; k <= 400; ++k) {
      const double beta = k / 400.0;
      const phase::Band band = phase::mBand(d, alpha, beta);
      if (band.empty()) { pen = false; continue; }
      const double x = std::min(kXmax, edge == 0 ? band.lo : band.hi);
      if (pen) cairo_line_to(cr, px(beta), py(x));
      else cairo_move_to(cr, px(beta), py(x));
      pen = true;
    }
    cairo_stroke(cr);
  }

  // Frame, ticks, labels.
  cairo_set_line_width(cr, 1.5);
  cairo_rectangle(cr, left, top, pw, ph);
  cairo_stroke(cr);
  char buf[32];
  for (int k = 0; k <= 5; ++k) {
    const double b = 0.2 * k;
    cairo_move_to(cr, px(b), top + ph);
    cairo_line_to(cr, px(b), top + ph + 6);
    std::snprintf(buf, sizeof buf, "%.1f", b);
    drawText(cr, buf, px(b), top + ph + 9, 0.5, 0.0, 13);
  }
  for (int k = 0; k <= 4; ++k) {
    const double x = 0.5 * k;
    cairo_move_to(cr, left - 6, py(x));
    cairo_line_to(cr, left, py(x));
    std::snprintf(buf, sizeof buf, "%.1f", x);
    drawText(cr, buf, left - 9, py(x), 1.0, 0.5, 13);
  }
  cairo_stroke(cr);
  drawText(cr, "size ratio R1/R2", left + 0.5 * pw, height - 22, 0.5, 1.0, 15);
  drawText(cr, d == phase::Diagram::VanDerWaals ? "sqrt(Gamma1/Gamma2)" : "cos(theta1)/cos(theta2)", 22, top + 0.5 * ph,
           0.5, 0.5, 15, -M_PI / 2);
  drawText(cr, title, 0.5 * width, 14, 0.5, 0.0, 16);
  drawText(cr, "grey: M phase (both R < 1); white: E; dashed: max R = 1.5, 2, 3; points: blue M, red E", 0.5 * width, 36, 0.5, 0.0, 12);

  // Points.
  for (const auto& p : points) {
    if (!(p.beta > 0 && p.beta <= 1 && p.x > 0 && p.x <= kXmax)) continue;
    const bool m = phase::ratios(d, alpha, p.beta, p.x).phase() == phase::Phase::M;
    cairo_new_path(cr);
    cairo_arc(cr, px(p.beta), py(p.x), 5, 0, 2 * M_PI);
    if (m) cairo_set_source_rgb(cr, 0.1, 0.35, 0.8);
    else cairo_set_source_rgb(cr, 0.85, 0.2, 0.1);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    drawText(cr, p.label, px(p.beta) + (p.beta > 0.85 ? -8 : 8), py(p.x) - 4, p.beta > 0.85 ? 1.0 : 0.0, 1.0, 12);
  }
  canvas.save(path);
}

}  // namespace dem
