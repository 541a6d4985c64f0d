// The cairo drawing helpers shared by the PNG figures (host only): an image canvas with a white
// background, an RGB colour setter and anchored text. Internal to src/output/.
#pragma once
#include <cairo.h>

#include <array>
#include <memory>
#include <stdexcept>
#include <string>

namespace dem::figure {

using Surface = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using Context = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;

struct Canvas {
  Surface surface;
  Context cr;
  Canvas(int w, int h)
      : surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h), cairo_surface_destroy),
        cr(cairo_create(surface.get()), cairo_destroy) {
    if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS || cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS)
      throw std::runtime_error("cairo: cannot create a " + std::to_string(w) + "x" + std::to_string(h) + " image");
    cairo_set_source_rgb(cr.get(), 1, 1, 1);
    cairo_paint(cr.get());
  }
  void save(const std::string& path) {
    cairo_surface_flush(surface.get());
    cairo_status_t st = cairo_surface_write_to_png(surface.get(), path.c_str());
    if (st != CAIRO_STATUS_SUCCESS)
      throw std::runtime_error("cairo: cannot write '" + path + "': " + cairo_status_to_string(st));
  }
};

inline void setColour(cairo_t* cr, const std::array<double, 3>& c, double scale = 1.0) {
  cairo_set_source_rgb(cr, c[0] * scale, c[1] * scale, c[2] * scale);
}

/// Draw `text` with its anchor point at (x, y): ax, ay in {0, 0.5, 1} = left/centre/right, top/middle/bottom.
inline void drawText(cairo_t* cr, const std::string& text, double x, double y, double ax, double ay, double size,
              double angle = 0.0) {
  cairo_save(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle);
  cairo_move_to(cr, -e.x_bearing - ax * e.width, -e.y_bearing - ay * e.height);
  cairo_show_text(cr, text.c_str());
  cairo_restore(cr);
}

}  // namespace dem::figure
