#include "core/forces/membrane/area_volume_constraint.hpp"

#include "core/base/error.hpp"

namespace hemo::forces {

AreaVolumeConstraint::AreaVolumeConstraint(std::shared_ptr<const cells::MembranePopulation> population,
                                           double kd, double ka, double kv)
    : MembraneForce(std::move(population)), kd_(kd), ka_(ka), kv_(kv) {
  if (!(kd >= 0) || !(ka >= 0) || !(kv >= 0))
    fail("area_volume_constraint: kd, ka and kv must be >= 0, got ", kd, ", ", ka, ", ", kv);
}

double AreaVolumeConstraint::cellForces(const Vec3* x, const Vec3*, int, uint64_t, double,
                                        Vec3* f) const {
  const auto& tris = population_->mesh().triangles();
  const auto& A0 = population_->triangleArea0();
  const double A0tot = population_->area0(), V0tot = population_->volume0();
  // volumes relative to the centroid keep round-off small for cells far from the origin
  const int nv = population_->verticesPerCell();
  Vec3 c = Vec3::Zero();
  for (int k = 0; k < nv; ++k) c += x[k];
  c /= nv;
  double area = 0, volume = 0;
  thread_local std::vector<double> triArea;  // scratch, reused across calls
  thread_local std::vector<Vec3> normal;
  triArea.resize(tris.size());
  normal.resize(tris.size());
  for (size_t t = 0; t < tris.size(); ++t) {
    const Vec3 &a = x[tris[t][0]], &b = x[tris[t][1]], &cc = x[tris[t][2]];
    const Vec3 n = (b - a).cross(cc - a);
    const double length = n.norm();
    triArea[t] = 0.5 * length;
    normal[t] = n * (1 / length);
    area += triArea[t];
    volume += mesh::signedVolume(a - c, b - c, cc - c);
  }
  const double globalFactor = ka_ * (area - A0tot) / A0tot;     // dV/dA
  const double volumeFactor = kv_ * (volume - V0tot) / V0tot;   // dV/dV
  double e = ka_ * (area - A0tot) * (area - A0tot) / (2 * A0tot) +
             kv_ * (volume - V0tot) * (volume - V0tot) / (2 * V0tot);
  for (size_t t = 0; t < tris.size(); ++t) {
    const int ia = tris[t][0], ib = tris[t][1], ic = tris[t][2];
    const Vec3 &a = x[ia], &b = x[ib], &cc = x[ic];
    const double strain = (triArea[t] - A0[t]) / A0[t];
    e += 0.5 * kd_ * strain * (triArea[t] - A0[t]);
    const double areaFactor = kd_ * strain + globalFactor;
    // dA/da = (b - c) x n / 2 and cyclic
    const Vec3& n = normal[t];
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
