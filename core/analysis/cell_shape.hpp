#pragma once
// Shape measures of one cell: the stretching diameters of section 2.3 and the gyration tensor
// of eq. (10).
#include <Eigen/Core>
#include <utility>
#include <vector>

namespace hemo::analysis {

using Vec3 = Eigen::Vector3d;

// D_A: the largest distance between a vertex of `plus` and one of `minus` (indices into x).
double axialDiameter(const std::vector<Vec3>& x, const std::vector<int>& plus,
                     const std::vector<int>& minus);
// D_T: the largest distance between two vertices projected on the plane normal to `axis`.
double transverseDiameter(const std::vector<Vec3>& x, const Vec3& axis);
// RMS and largest distance between current vertices and the reference ones after the best
// rigid-body alignment (Kabsch): how far a cell is from its rest shape, bumps included.
std::pair<double, double> rigidDeviation(const std::vector<Vec3>& reference,
                                         const std::vector<Vec3>& current);
// Eq. (10): G_mn = (1/N) sum (r_m - r_m^C)(r_n - r_n^C).
Eigen::Matrix3d gyrationTensor(const std::vector<Vec3>& x);

}  // namespace hemo::analysis
