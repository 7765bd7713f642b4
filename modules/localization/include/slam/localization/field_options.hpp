#pragma once

namespace slam::localization {

/// The saved map as the filter reads it (FieldMap): a likelihood field of
/// the occupied cells and the free space a robot can stand in.
struct FieldOptions {
  double occupied_threshold = 0.65;  ///< p(occupied) above: an obstacle
  double free_threshold = 0.35;      ///< p(occupied) below: seen free
  double clearance = 0.15;           ///< m; free cells closer to an obstacle hold no particles
  double sigma = 0.1;                ///< m; spread of an end point around the nearest obstacle
  double z_hit = 0.9;                ///< weight of the field in a point's likelihood...
  double z_rand = 0.1;               ///< ...and of a flat floor (points the map does not explain)
  /// The scan counts as this many independent beams: log-likelihood = beams x
  /// the mean per-point log-likelihood (neighbouring beams are correlated).
  double beams = 20;
  double point_spacing = 0.1;  ///< m; end points closer than this to a kept one are dropped...
  int max_points = 120;        ///< ...and at most this many are used, evenly over the scan
  double min_range = 0.1;      ///< m; shorter returns are not used
  double max_range = 20.0;     ///< m; longer returns are not used (far points are noisy)
  bool refine = true;          ///< a converged estimate is refined on the field (Gauss-Newton)
  int refine_iterations = 8;
  double refine_sigma = 0.3;   ///< std of (1 - field) per point in the refinement
};

template <class Keys>
void declare_options(Keys& k, FieldOptions& o) {
  k.add("occupied_threshold", o.occupied_threshold, "Map cells with p(occupied) above this are obstacles.");
  k.add("free_threshold", o.free_threshold, "Map cells with p(occupied) below this are free space.");
  k.add("clearance", o.clearance, "No particle starts closer than this to an obstacle (m).");
  k.add("sigma", o.sigma, "Likelihood field: std of an end point around the nearest obstacle (m).");
  k.add("z_hit", o.z_hit, "Likelihood field: weight of the field in a point's likelihood.");
  k.add("z_rand", o.z_rand, "Likelihood field: weight of a flat floor (points the map does not explain).");
  k.add("beams", o.beams, "The scan counts as this many independent beams.");
  k.add("point_spacing", o.point_spacing, "End points closer than this to a kept one are dropped (m).");
  k.add("max_points", o.max_points, "At most this many end points per scan.");
  k.add("min_range", o.min_range, "Shorter returns are not used (m).");
  k.add("max_range", o.max_range, "Longer returns are not used (m).");
  k.add("refine", o.refine, "Refine the converged estimate on the likelihood field (Gauss-Newton).");
  k.add("refine_iterations", o.refine_iterations, "Refinement steps.");
  k.add("refine_sigma", o.refine_sigma, "Refinement: std of (1 - field) per end point.");
}

}  // namespace slam::localization
