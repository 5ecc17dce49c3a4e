// Flow prediction for the circular matching (see flow_prediction.h).
#include "flow_prediction.h"

#include <algorithm>

namespace asv::vision {
namespace {

// Median of the components (x and y separately) of `v`; zero when empty.
Eigen::Vector2d MedianFlow(std::vector<Eigen::Vector2d> v) {
  if (v.empty()) return Eigen::Vector2d::Zero();
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end(), [](const auto& a, const auto& b) { return a.x() < b.x(); });
  const double x = mid->x();
  std::nth_element(v.begin(), mid, v.end(), [](const auto& a, const auto& b) { return a.y() < b.y(); });
  return {x, mid->y()};
}

}  // namespace

FlowPrediction PredictFlow(const StereoRig& rig, const StereoFeatures& kf_features,
                           const std::vector<std::optional<Eigen::Vector3d>>& kf_points, const Transform& prior,
                           int radius_px) {
  FlowPrediction pred;
  pred.radius_px = radius_px;
  const std::size_t n = kf_features.left.features.size();
  pred.flow_left_px.assign(n, Eigen::Vector2d::Zero());
  pred.flow_right_px.assign(n, Eigen::Vector2d::Zero());
  std::vector<bool> known(n, false);
  std::vector<Eigen::Vector2d> all_l, all_r;
  const PinholeCamera& cam = rig.camera;
  const Eigen::Vector3d b(rig.baseline_m, 0.0, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = kf_points[i];
    if (!p) continue;
    const Eigen::Vector3d q = prior * *p;
    const auto l0 = cam.Project(*p), r0 = cam.Project(*p - b);
    const auto l1 = cam.Project(q), r1 = cam.Project(q - b);
    if (!l0 || !r0 || !l1 || !r1) continue;
    pred.flow_left_px[i] = *l1 - *l0;
    pred.flow_right_px[i] = *r1 - *r0;
    known[i] = true;
    all_l.push_back(pred.flow_left_px[i]);
    all_r.push_back(pred.flow_right_px[i]);
  }
  std::vector<double> depths;
  for (const auto& p : kf_points) {
    if (p) depths.push_back(p->z());
  }
  if (!depths.empty()) {
    std::nth_element(depths.begin(), depths.begin() + static_cast<std::ptrdiff_t>(depths.size() / 2), depths.end());
    const double z_med = depths[depths.size() / 2];
    for (std::size_t i = 0; i < n; ++i) {
      if (known[i]) continue;
      const Eigen::Vector3d p = cam.Backproject(kf_features.left.features[i].uv, z_med);
      const Eigen::Vector3d q = prior * p;
      const auto l0 = cam.Project(p), r0 = cam.Project(p - b);
      const auto l1 = cam.Project(q), r1 = cam.Project(q - b);
      if (!l0 || !r0 || !l1 || !r1) continue;
      pred.flow_left_px[i] = *l1 - *l0;
      pred.flow_right_px[i] = *r1 - *r0;
      known[i] = true;
    }
  }
  const Eigen::Vector2d med_l = MedianFlow(all_l), med_r = MedianFlow(all_r);
  for (std::size_t i = 0; i < n; ++i) {
    if (known[i]) continue;
    pred.flow_left_px[i] = med_l;
    pred.flow_right_px[i] = med_r;
  }
  return pred;
}


}  // namespace asv::vision
