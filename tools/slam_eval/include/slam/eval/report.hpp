#pragma once
// What one run of slam_eval reports: the text summary and the JSON document.
#include <string>

#include "slam/eval/trajectory_eval.hpp"
#include "slam/io/json_file.hpp"

namespace slam::eval {

/// Everything one run of slam_eval computes; absent parts are not written.
struct Report {
  std::string estimate_path;
  double tolerance = 1e-3;
  mrpt::poses::CPose2D frame;  ///< frame evaluated, on the estimate's body (identity: the body itself)
  std::size_t estimate_poses = 0;
  bool has_relations = false;
  std::string relations_path;
  RelationResult relations;
  std::vector<Relation> relation_list;  ///< the file's relations (for the worst ones' stamps)
  bool has_ground_truth = false;
  std::string ground_truth_path;
  AteResult ate;
  RpeResult rpe;
};
/// Human-readable multi-line summary.
std::string format_summary(const Report& r);
/// JSON document (keys documented in main.cpp); write it with io::write_json_file.
io::Json to_json(const Report& r);

}  // namespace slam::eval
