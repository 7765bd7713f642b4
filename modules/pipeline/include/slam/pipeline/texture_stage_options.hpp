#pragma once
#include <string>

#include "slam/texture/texture_builder.hpp"

namespace slam::pipeline {

/// [texture]: the floor texture map (and optional 3-D exports) from the RGB-D frames.
struct TextureStageOptions {
  std::string trajectory;
  double rgb_pair_tolerance = 0.05;
  double resolution = 0.05, margin = 5.0;
  std::string paint_cells = "free";  ///< all | known | free: which occupancy-map cells the texture may paint
  texture::TextureOptions builder;
};

template <class Keys>
void declare_options(Keys& k, TextureStageOptions& o) {
  k.path("trajectory", o.trajectory, "TUM trajectory to texture with (e.g. the ground truth); empty = the final SLAM estimate.");
  k.add("rgb_pair_tolerance", o.rgb_pair_tolerance, "Seconds: a disparity frame pairs with the nearest RGB frame this close; others are skipped and counted.");
  k.add("resolution", o.resolution, "Cell size (m) when no occupancy map sets the grid.");
  k.add("margin", o.margin, "Metres around the trajectory when no occupancy map sets the grid.");
  k.choice("paint_cells", o.paint_cells, {"all", "known", "free"}, "Which cells of the occupancy map the floor texture may paint: free (a pose error cannot smear the floor into walls or beyond them), known (free or occupied), or all.");
  declare_options(k, o.builder);
}

}  // namespace slam::pipeline
