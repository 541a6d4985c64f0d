// A grid of PNG images with a caption above each (cairo, host only): the side-by-side end states
// of a study (dry against wet, as the source's fig. 21).
#pragma once
#include <string>
#include <vector>

namespace dem {

struct MontageTile {
  std::string caption;
  std::string png;  ///< path of an existing PNG
};

/// Tiles are scaled to the size of the first one (or to `tile_width` pixels wide, keeping its aspect,
/// when > 0) and laid out row by row, `columns` per row, under an optional title. Throws
/// std::runtime_error naming a PNG that cannot be read, or the output.
void writeMontage(const std::string& path, const std::vector<MontageTile>& tiles, int columns,
                  const std::string& title = "", int tile_width = 0);

}  // namespace dem
