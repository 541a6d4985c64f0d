// Shear-cell figures; see shear_figures.hpp.
#include "output/shear_figures.hpp"

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <stdexcept>

#include "output/cairo_canvas.hpp"
#include "output/images.hpp"
#include "output/montage.hpp"

namespace dem {

namespace {

[[noreturn]] void bad(const char* who, const std::string& what) {
  throw std::invalid_argument(std::string(who) + ": " + what);
}

}  // namespace

void drawShearCellSideView(const std::string& path, const ShearState& s, const ShearCellGeometry& g,
                           const std::string& title, int max_px) {
  const char* who = "drawShearCellSideView";
  if (!(g.length > 0) || !std::isfinite(g.length)) bad(who, "length must be finite and > 0");
  if (!(g.height > 0) || !std::isfinite(g.height)) bad(who, "height must be finite and > 0");
  if (max_px < 200) bad(who, "max_px must be >= 200 (got " + std::to_string(max_px) + ")");
  const std::size_t n = s.x.size();
  const std::pair<const char*, std::size_t> sizes[] = {{"y", s.y.size()},           {"z", s.z.size()},
                                                       {"radius", s.radius.size()}, {"species", s.species.size()},
                                                       {"bed", s.bed.size()}};
  for (const auto& [name, m] : sizes)
    if (m != n) bad(who, std::string(name) + " has " + std::to_string(m) + " entries but x has " + std::to_string(n));

  const double L = g.length, H = g.height;
  // Vertical extent: the cell plus the floor and lid beads, at most H beyond either plane.
  double y_lo = 0, y_hi = H;
  for (std::size_t i = 0; i < n; ++i)
    if (std::isfinite(s.y[i])) y_lo = std::min(y_lo, s.y[i] - s.radius[i]), y_hi = std::max(y_hi, s.y[i] + s.radius[i]);
  y_lo = std::max(y_lo, -H), y_hi = std::min(y_hi, 2 * H);
  const double margin = 12, title_px = 40;
  const double scale = std::min((max_px - 2 * margin) / L, (max_px - 2 * margin - title_px) / (y_hi - y_lo));
  const int width = std::max(64, int(std::ceil(L * scale + 2 * margin)));
  const int height = std::max(64, int(std::ceil((y_hi - y_lo) * scale + 2 * margin + title_px)));
  figure::Canvas canvas(width, height);
  cairo_t* cr = canvas.cr.get();
  const double ox = margin, oy = title_px + margin + y_hi * scale;  // pixel of (x, y) = (0, 0)
  auto px = [&](double x) { return ox + x * scale; };
  auto py = [&](double y) { return oy - y * scale; };  // y up

  cairo_rectangle(cr, px(0), py(H), L * scale, H * scale);  // the cell between floor and lid
  cairo_set_source_rgb(cr, 0.94, 0.94, 0.94);
  cairo_fill(cr);

  cairo_save(cr);
  cairo_rectangle(cr, px(0), py(y_hi), L * scale, (y_hi - y_lo) * scale);  // periodic images end at x = 0, L
  cairo_clip(cr);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.z[a] < s.z[b]; });
  const double zmin = n ? s.z[order.front()] : 0, zmax = n ? s.z[order.back()] : 0;
  const std::array<double, 3> grey = {0.55, 0.55, 0.55};
  for (std::size_t i : order) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
    const double depth = zmax > zmin ? (zmax - s.z[i]) / (zmax - zmin) : 0.0;
    const double shade = 1.0 - 0.35 * depth;
    const double r = s.radius[i], r_px = r * scale;
    const auto c = s.bed[i] ? speciesColour(s.species[i]) : grey;
    const double xw = s.x[i] - L * std::floor(s.x[i] / L);
    for (double shift : {0.0, L, -L}) {
      const double xc = xw + shift;
      if (xc + r < 0 || xc - r > L) continue;
      cairo_new_path(cr);
      cairo_arc(cr, px(xc), py(s.y[i]), r_px, 0, 2 * M_PI);
      figure::setColour(cr, c, shade);
      if (r_px >= 2.0) {
        cairo_fill_preserve(cr);
        figure::setColour(cr, c, 0.45 * shade);
        cairo_set_line_width(cr, std::clamp(0.12 * r_px, 0.5, 1.5));
        cairo_stroke(cr);
      } else {
        cairo_fill(cr);
      }
    }
  }
  cairo_restore(cr);

  cairo_set_line_width(cr, 2.0);
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);  // floor and lid plane
  for (double y : {0.0, H}) {
    cairo_move_to(cr, px(0), py(y));
    cairo_line_to(cr, px(L), py(y));
    cairo_stroke(cr);
  }
  cairo_set_line_width(cr, 1.0);  // the periodic ends, thin
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  for (double x : {0.0, L}) {
    cairo_move_to(cr, px(x), py(y_hi));
    cairo_line_to(cr, px(x), py(y_lo));
    cairo_stroke(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  figure::drawText(cr, title, 0.5 * width, 0.25 * title_px, 0.5, 0.0, std::min(0.5 * title_px, 0.04 * width + 8));
  canvas.save(path);
}

void plotShearProfiles(const std::string& path, const std::string& title,
                       const std::vector<NamedShearProfile>& profiles, ShearProfileQuantity quantity) {
  const char* who = "plotShearProfiles";
  if (profiles.empty()) bad(who, "no profiles to plot");
  std::vector<PlotSeries> conc, vel;
  bool any_moving = false;
  for (const auto& np : profiles) {
    const ShearProfiles& p = np.profile;
    const std::size_t nb = p.y_norm.size();
    if (nb < 1) bad(who, "profile '" + np.name + "' has bins < 1 (no bins)");
    if (!(p.height > 0)) bad(who, "profile '" + np.name + "' has height <= 0");
    if (p.c_norm.size() != nb || p.u_norm.size() != nb)
      bad(who, "profile '" + np.name + "' has " + std::to_string(p.c_norm.size()) + " c_norm and " +
                   std::to_string(p.u_norm.size()) + " u_norm values but " + std::to_string(nb) + " bins");
    conc.push_back({np.name, p.c_norm, p.y_norm});
    vel.push_back({np.name, p.u_norm, p.y_norm});  // all NaN when lid_speed = 0: in the legend, not drawn
    any_moving |= p.lid_speed != 0;
  }
  if (quantity != ShearProfileQuantity::Concentration && !any_moving)
    bad(who, "every profile has lid_speed 0: u/U is undefined");
  const char* c_label = "c_small / c_small(bed)";
  if (quantity == ShearProfileQuantity::Concentration) return plotSeries(path, title, c_label, "y / H", conc);
  if (quantity == ShearProfileQuantity::Velocity) return plotSeries(path, title, "u / U", "y / H", vel);

  // Both: two panels through temporary PNGs, removed whatever happens.
  struct Remove {
    std::vector<std::string> files;
    ~Remove() {
      for (const auto& f : files) std::remove(f.c_str());
    }
  } tmp{{path + ".tmp-c.png", path + ".tmp-u.png"}};
  PlotOptions o;
  o.width = 640;
  o.height = 600;
  plotSeries(tmp.files[0], "small-bead concentration", c_label, "y / H", conc, o);
  plotSeries(tmp.files[1], "streamwise velocity", "u / U", "y / H", vel, o);
  writeMontage(path, {{"", tmp.files[0]}, {"", tmp.files[1]}}, 2, title);
}

}  // namespace dem
