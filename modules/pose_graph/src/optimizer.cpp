#include "optimizer.hpp"

#include <mrpt/graphs/CNetworkOfPoses.h>
#include <mrpt/graphslam/levmarq.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace slam::pose_graph {
namespace {

using mrpt::poses::CPose2D;

CPose2D residual(const Edge& e, const std::vector<CPose2D>& est) { return (-e.z) + ((-est[e.from]) + est[e.to]); }

void solve(Graph& graph, int iterations, RefineStats& stats) {
  auto& est = graph.poses;
  mrpt::graphs::CNetworkOfPoses2DInf g;
  for (std::size_t i = 0; i < est.size(); ++i) g.nodes[i] = est[i];
  g.root = 0;
  for (const auto& e : graph.edges) {
    if (!e.active) continue;
    mrpt::math::CMatrixDouble33 inf;
    inf.setZero();
    inf(0, 0) = inf(1, 1) = 1.0 / (e.sigma_xy * e.sigma_xy);
    inf(2, 2) = 1.0 / (e.sigma_phi * e.sigma_phi);
    g.insertEdge(e.from, e.to, mrpt::poses::CPosePDFGaussianInf(e.z, inf));
  }
  mrpt::graphslam::TResultInfoSpaLevMarq info;
  mrpt::containers::yaml params = mrpt::containers::yaml::Map();
  params["max_iterations"] = static_cast<uint64_t>(iterations);
  mrpt::graphslam::optimize_graph_spa_levmarq(g, info, nullptr, params);
  for (std::size_t i = 0; i < est.size(); ++i) est[i] = g.nodes.at(i);
  ++stats.optimizations;
}

}  // namespace

void optimize(Graph& graph, const RefineOptions& o, int iterations, int max_rounds, RefineStats& stats) {
  solve(graph, iterations, stats);
  for (int round = 0; round < max_rounds; ++round) {
    // Drop the worst closure and, in the same round, every other one at
    // least half as inconsistent: a large graph can hold hundreds of bad
    // closures, and one solve per closure dominated the run time.
    double worst = 1.0;
    std::vector<std::pair<double, Edge*>> violators;
    for (auto& e : graph.edges) {
      if (!e.loop || !e.active) continue;
      const CPose2D r = residual(e, graph.poses);
      const double q = std::max(r.norm() / o.outlier_xy, std::abs(r.phi()) / o.outlier_phi);
      if (q > 1.0) violators.emplace_back(q, &e);
      worst = std::max(worst, q);
    }
    if (violators.empty()) break;
    for (auto& [q, e] : violators) {
      if (q < 0.5 * worst) continue;
      e->active = false;
      ++stats.loop_closures_rejected;
    }
    solve(graph, iterations, stats);
  }
}

}  // namespace slam::pose_graph
