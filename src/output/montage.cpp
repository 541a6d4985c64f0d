// PNG montage; see montage.hpp.
#include "output/montage.hpp"

#include <cairo.h>

#include <algorithm>
#include <stdexcept>

#include "output/cairo_canvas.hpp"

namespace dem {

void writeMontage(const std::string& path, const std::vector<MontageTile>& tiles, int columns,
                  const std::string& title, int tile_width) {
  if (tiles.empty() || columns < 1) throw std::invalid_argument("writeMontage: no tiles, or columns < 1");
  std::vector<figure::Surface> img;
  for (const auto& t : tiles) {
    figure::Surface s(cairo_image_surface_create_from_png(t.png.c_str()), cairo_surface_destroy);
    if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS)
      throw std::runtime_error("montage: cannot read PNG '" + t.png + "'");
    img.push_back(std::move(s));
  }
  const int w0 = cairo_image_surface_get_width(img[0].get()), h0 = cairo_image_surface_get_height(img[0].get());
  const int w = tile_width > 0 ? tile_width : w0, h = tile_width > 0 ? std::max(1, h0 * tile_width / w0) : h0;
  const int cap = 28, head = title.empty() ? 0 : 36;
  const int rows = (int(tiles.size()) + columns - 1) / columns;
  const int cols = std::min(columns, int(tiles.size()));
  figure::Canvas canvas(cols * w, head + rows * (h + cap));
  cairo_t* cr = canvas.cr.get();
  cairo_set_source_rgb(cr, 0, 0, 0);
  if (head) figure::drawText(cr, title, 0.5 * cols * w, 8, 0.5, 0.0, 20);
  for (size_t k = 0; k < tiles.size(); ++k) {
    const int c = int(k) % columns, r = int(k) / columns;
    const double x0 = c * w, y0 = head + r * (h + cap);
    cairo_set_source_rgb(cr, 0, 0, 0);
    figure::drawText(cr, tiles[k].caption, x0 + 0.5 * w, y0 + 5, 0.5, 0.0, 16);
    const double sx = double(w) / cairo_image_surface_get_width(img[k].get());
    const double sy = double(h) / cairo_image_surface_get_height(img[k].get());
    cairo_save(cr);
    cairo_translate(cr, x0, y0 + cap);
    cairo_scale(cr, sx, sy);
    cairo_set_source_surface(cr, img[k].get(), 0, 0);
    cairo_paint(cr);
    cairo_restore(cr);
  }
  canvas.save(path);
}

}  // namespace dem
