#include "core/analysis/cell_shape.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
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

std::pair<double, double> rigidDeviation(const std::vector<Vec3>& ref, const std::vector<Vec3>& cur) {
  const size_t n = ref.size();
  Vec3 cr = Vec3::Zero(), cc = Vec3::Zero();
  for (size_t i = 0; i < n; ++i) cr += ref[i], cc += cur[i];
  cr /= n;
  cc /= n;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < n; ++i) H += (ref[i] - cr) * (cur[i] - cc).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) D(2, 2) = -1;
  const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();  // ref -> cur
  double sum2 = 0, worst = 0;
  for (size_t i = 0; i < n; ++i) {
    double d2 = (R * (ref[i] - cr) + cc - cur[i]).squaredNorm();
    sum2 += d2;
    worst = std::max(worst, d2);
  }
  return {std::sqrt(sum2 / n), std::sqrt(worst)};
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
