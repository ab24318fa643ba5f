#include "core/forces/membrane/area_volume_constraint.hpp"

#include "core/base/error.hpp"

namespace hemo::forces {

AreaVolumeConstraint::AreaVolumeConstraint(std::shared_ptr<const cells::MembranePopulation> population,
                                           double kd, double ka, double kv)
    : MembraneForce(std::move(population)), kd_(kd), ka_(ka), kv_(kv) {
  if (!(kd >= 0) || !(ka >= 0) || !(kv >= 0))
    fail("area_volume_constraint: kd, ka and kv must be >= 0, got ", kd, ", ", ka, ", ", kv);
}

double AreaVolumeConstraint::cellForces(const CellGeometry& g, const Vec3* x, const Vec3*, int, uint64_t,
                                        double, Vec3* f) const {
  const auto& tris = population_->mesh().triangles();
  const auto& A0 = population_->triangleArea0();
  const double A0tot = population_->area0(), V0tot = population_->volume0();
  // volumes relative to the centroid keep round-off small for cells far from the origin
  const int nv = population_->verticesPerCell();
  Vec3 c = Vec3::Zero();
  for (int k = 0; k < nv; ++k) c += x[k];
  c /= nv;
  double area = 0, volume = 0;
  for (size_t t = 0; t < tris.size(); ++t) {
    area += 0.5 * g.normalLength2[t] * g.inverseNormalLength[t];
    volume += mesh::signedVolume(x[tris[t][0]] - c, x[tris[t][1]] - c, x[tris[t][2]] - c);
  }
  const double globalFactor = ka_ * (area - A0tot) / A0tot;     // dV/dA
  const double volumeFactor = kv_ * (volume - V0tot) / V0tot;   // dV/dV
  double e = ka_ * (area - A0tot) * (area - A0tot) / (2 * A0tot) +
             kv_ * (volume - V0tot) * (volume - V0tot) / (2 * V0tot);
  for (size_t t = 0; t < tris.size(); ++t) {
    const int ia = tris[t][0], ib = tris[t][1], ic = tris[t][2];
    const Vec3 &a = x[ia], &b = x[ib], &cc = x[ic];
    const double triArea = 0.5 * g.normalLength2[t] * g.inverseNormalLength[t];
    const double strain = (triArea - A0[t]) / A0[t];
    e += 0.5 * kd_ * strain * (triArea - A0[t]);
    const double areaFactor = kd_ * strain + globalFactor;
    // dA/da = (b - c) x n / 2 and cyclic
    const Vec3 n = g.normal[t] * g.inverseNormalLength[t];
    const double half = 0.5 * areaFactor;
    f[ia] -= half * (b - cc).cross(n);
    f[ib] -= half * (cc - a).cross(n);
    f[ic] -= half * (a - b).cross(n);
    // dV/da = (b x c) / 6 and cyclic, about the centroid
    const Vec3 ra = a - c, rb = b - c, rc = cc - c;
    const double v6 = volumeFactor * (1.0 / 6);
    f[ia] -= v6 * rb.cross(rc);
    f[ib] -= v6 * rc.cross(ra);
    f[ic] -= v6 * ra.cross(rb);
  }
  return e;
}

}  // namespace hemo::forces
