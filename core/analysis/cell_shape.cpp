#include "core/analysis/cell_shape.hpp"

#include <Eigen/Geometry>
#include <algorithm>

namespace hemo::analysis {

double axialDiameter(const std::vector<Vec3>& x, const std::vector<int>& plus,
                     const std::vector<int>& minus) {
  double best = 0;
  for (int i : plus)
    for (int j : minus) best = std::max(best, (x[i] - x[j]).squaredNorm());
  return std::sqrt(best);
}

double transverseDiameter(const std::vector<Vec3>& x, const Vec3& axis) {
  const Vec3 n = axis.normalized();
  std::vector<Vec3> q(x.size());
  for (size_t i = 0; i < x.size(); ++i) q[i] = x[i] - x[i].dot(n) * n;
  double best = 0;
  for (size_t i = 0; i < q.size(); ++i)
    for (size_t j = i + 1; j < q.size(); ++j) best = std::max(best, (q[i] - q[j]).squaredNorm());
  return std::sqrt(best);
}

Eigen::Matrix3d gyrationTensor(const std::vector<Vec3>& x) {
  Vec3 c = Vec3::Zero();
  for (const auto& xi : x) c += xi;
  c /= x.size();
  Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
  for (const auto& xi : x) G += (xi - c) * (xi - c).transpose();
  return G / x.size();
}

}  // namespace hemo::analysis
