#include "core/cells/cell_packing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "core/base/error.hpp"
#include "core/base/parallel_failure.hpp"
#include "core/base/rng.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/forces/membrane/membrane_registry.hpp"
#include "core/mesh/inside.hpp"

namespace hemo::cells {

double fluidVolume(const walls::Shape& shape, const std::array<double, 3>& box, double points) {
  const double boxVolume = box[0] * box[1] * box[2];
  const double h = std::cbrt(boxVolume / points);
  std::array<int, 3> n;
  for (int a = 0; a < 3; ++a) n[a] = std::max(1, static_cast<int>(std::ceil(box[a] / h)));
  long long inside = 0;
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) {
        const walls::Point x{(i + 0.5) * box[0] / n[0], (j + 0.5) * box[1] / n[1],
                             (k + 0.5) * box[2] / n[2]};
        if (shape.distance(x) < 0) ++inside;
      }
  return boxVolume * static_cast<double>(inside) / (static_cast<double>(n[0]) * n[1] * n[2]);
}

namespace {

// The cells being packed: every cell's vertices unwrapped around its own centroid, and the
// geometry they move in.
class Packer {
 public:
  explicit Packer(const PackingSetup& s) : s_(s), nv_(s.mesh.vertexCount()) {}

  // wrapped copy of x along the periodic axes
  Vec3 wrap(const Vec3& x) const {
    Vec3 y = x;
    for (int a = 0; a < 3; ++a)
      if (s_.periodic[a]) y[a] -= s_.box[a] * std::floor(y[a] / s_.box[a]);
    return y;
  }
  double wallDistance(const Vec3& x) const {
    if (!s_.shape) return -1e300;
    const Vec3 y = wrap(x);
    return s_.shape->distance({y.x(), y.y(), y.z()});
  }
  Vec3 wallNormal(const Vec3& x, double d) const {
    const Vec3 y = wrap(x);
    const walls::Point g = s_.shape->forwardGradient({y.x(), y.y(), y.z()}, d);
    return Vec3(g[0], g[1], g[2]);
  }
  // minimum-image separation b - a
  Vec3 separation(const Vec3& a, const Vec3& b) const {
    Vec3 d = b - a;
    for (int k = 0; k < 3; ++k)
      if (s_.periodic[k]) d[k] -= s_.box[k] * std::round(d[k] / s_.box[k]);
    return d;
  }

  // Cells placed at random at linear size `scale`: centres uniform in the box, orientations
  // uniform, kept where every vertex is wallGap inside the wall, gap away from every vertex of
  // the cells before and no cell's centre within another's reach. Returns the number placed.
  int place(int count, double scale, int attemptsPerCell) {
    x_.clear();
    setGap(scale);
    const auto& ref = s_.mesh.vertices();
    const Vec3 c0 = s_.mesh.centroid();
    double reach = 0;
    for (const auto& r : ref) reach = std::max(reach, (r - c0).norm());
    reach *= scale;
    std::vector<Vec3> centres;
    std::vector<Vec3> trial(nv_);
    for (int cell = 0; cell < count; ++cell) {
      bool placed = false;
      for (int attempt = 0; attempt < attemptsPerCell && !placed; ++attempt) {
        const uint64_t key =
            stepKey(s_.seed, static_cast<uint64_t>(cell) * 1000003ULL + attempt, 17);
        double u[6];
        for (int k = 0; k < 6; ++k) u[k] = uniform01(key + 0x9e3779b97f4a7c15ULL * (k + 1));
        const Vec3 centre(u[0] * s_.box[0], u[1] * s_.box[1], u[2] * s_.box[2]);
        if (wallDistance(centre) > -s_.wallGap) continue;
        bool far = true;
        for (const auto& c : centres)
          if (separation(c, centre).norm() < reach) far = false;
        if (!far) continue;
        // uniform rotation from three uniforms (Shoemake)
        const double a = std::sqrt(1 - u[3]), b = std::sqrt(u[3]);
        const Eigen::Quaterniond q(b * std::cos(2 * M_PI * u[5]), a * std::sin(2 * M_PI * u[4]),
                                   a * std::cos(2 * M_PI * u[4]), b * std::sin(2 * M_PI * u[5]));
        const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
        bool ok = true;
        for (int k = 0; k < nv_ && ok; ++k) {
          trial[k] = centre + scale * (R * (ref[k] - c0));
          if (wallDistance(trial[k]) > -s_.wallGap) ok = false;
        }
        if (!ok) continue;
        for (size_t k = 0; k < x_.size() && ok; ++k)
          for (int m = 0; m < nv_ && ok; ++m)
            if (separation(x_[k], trial[m]).squaredNorm() < gap_ * gap_) ok = false;
        if (!ok) continue;
        x_.insert(x_.end(), trial.begin(), trial.end());
        centres.push_back(centre);
        placed = true;
      }
      if (!placed) return cell;
    }
    return count;
  }

  int cells() const { return static_cast<int>(x_.size()) / nv_; }

  // The membrane terms of a cell at linear size `scale`, and the relaxation's mobility from the
  // stiffest mode of the cell at rest.
  void setScale(double scale) {
    setGap(scale);
    population_ = std::make_shared<MembranePopulation>("packing", s_.mesh.scaled(scale), 0);
    RbcParameters q = s_.parameters;
    if (q.area0 != 0 || q.volume0 != 0) {
      q.area0 *= scale * scale;
      q.volume0 *= scale * scale * scale;
      population_->setTargets(q.area0, q.volume0);
    }
    terms_.clear();
    forces::MembraneTermOptions options;
    for (const char* name : {"springs", "bending", "area_volume"})
      terms_.push_back(forces::membraneTermEntry(name).make(population_, q, options));
    // power iteration on the Hessian (central differences of the forces) of the cell at rest
    std::vector<Vec3> x0 = population_->mesh().vertices(), v(nv_), xp(nv_), xm(nv_), fp(nv_),
                      fm(nv_);
    for (int k = 0; k < nv_; ++k)
      v[k] = Vec3(uniform01(stepKey(7, k, 1)) - 0.5, uniform01(stepKey(7, k, 2)) - 0.5,
                  uniform01(stepKey(7, k, 3)) - 0.5);
    double lambda = 0;
    const double eps = 1e-5 * std::sqrt(population_->area0());
    for (int it = 0; it < 60; ++it) {
      double norm = 0;
      for (const auto& w : v) norm += w.squaredNorm();
      norm = std::sqrt(norm);
      for (int k = 0; k < nv_; ++k) {
        v[k] /= norm;
        xp[k] = x0[k] + eps * v[k];
        xm[k] = x0[k] - eps * v[k];
      }
      cellForce(xp.data(), fp.data());
      cellForce(xm.data(), fm.data());
      double hv = 0;
      for (int k = 0; k < nv_; ++k) {
        v[k] = (fm[k] - fp[k]) / (2 * eps);
        hv += v[k].squaredNorm();
      }
      lambda = std::sqrt(hv);
    }
    // contact springs an eighth as stiff; with up to about six contacts a vertex the stiffest
    // mode is below 1.75 lambda, and steps of 0.9 / that are stable
    repulsion_ = lambda / 8;
    mobility_ = 0.9 / (1.75 * lambda);
  }

  // Overdamped steps x += mobility F (each vertex's step at most maxStep) until the worst gap
  // or wall violation is below `tolerance` (after at least minIterations) or `iterations` are
  // done; returns the worst violation.
  double relax(int iterations, int minIterations, double tolerance, long& done) {
    const int n = cells();
    f_.resize(x_.size());
    double worst = 0;
    const double maxStep = 0.05 * std::max(s_.gap, 0.1);
    for (int it = 0; it < iterations; ++it) {
      worst = forcesAndViolation(f_);
      if (worst < tolerance && it >= minIterations) break;
#pragma omp parallel for schedule(static) num_threads(s_.threads)
      for (int c = 0; c < n; ++c) {
        // the contacts' net force and torque move the cell as a whole (a vertex's own steps
        // would carry a cell with few contacts away far too slowly): a translation and a
        // rotation that would take up half of the contacts' mean overlap
        const Vec3 centre = centroid(c);
        Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
        double contacts = 0, lever2 = 0;
        for (int k = c * nv_; k < (c + 1) * nv_; ++k) {
          if (fext_[k].squaredNorm() == 0) continue;
          const Vec3 r = x_[k] - centre;
          force += fext_[k];
          torque += r.cross(fext_[k]);
          contacts += 1;
          lever2 += r.squaredNorm();
        }
        Vec3 shift = Vec3::Zero(), turn = Vec3::Zero();
        if (contacts > 0) {
          shift = 0.5 * force / (repulsion_ * contacts);
          if (shift.norm() > maxStep) shift *= maxStep / shift.norm();
          turn = 0.5 * torque / (repulsion_ * lever2);
          if (turn.norm() > 0.02) turn *= 0.02 / turn.norm();
        }
        const Eigen::Matrix3d R =
            turn.norm() > 0 ? Eigen::AngleAxisd(turn.norm(), turn.normalized()).toRotationMatrix()
                            : Eigen::Matrix3d::Identity();
        for (int k = c * nv_; k < (c + 1) * nv_; ++k) {
          Vec3 step = mobility_ * f_[k];
          const double length = step.norm();
          if (length > maxStep) step *= maxStep / length;
          x_[k] = centre + shift + R * (x_[k] + step - centre);
        }
      }
      ++done;
    }
    return worst;
  }

  // Scales every cell about its centroid by `factor`.
  void grow(double factor) {
    for (int c = 0; c < cells(); ++c) {
      const Vec3 centre = centroid(c);
      for (int k = c * nv_; k < (c + 1) * nv_; ++k) x_[k] = centre + factor * (x_[k] - centre);
    }
  }

  // Vertices of any cell inside another cell (0 when no membranes cross).
  int verticesInsideOthers() const {
    std::vector<std::vector<Vec3>> shapes(cells());
    for (int c = 0; c < cells(); ++c)
      shapes[c].assign(x_.begin() + c * nv_, x_.begin() + (c + 1) * nv_);
    auto image = [this](const Vec3& d) { return separation(Vec3::Zero(), d); };
    return static_cast<int>(
        mesh::verticesInsideOthers(shapes, s_.mesh.triangles(), image, s_.threads));
  }

  Vec3 centroid(int c) const {
    Vec3 s = Vec3::Zero();
    for (int k = c * nv_; k < (c + 1) * nv_; ++k) s += x_[k];
    return s / nv_;
  }
  const std::vector<Vec3>& positions() const {
    return x_;
  }

  // Smallest distance between vertices of different cells (infinity for fewer than two cells)
  // and largest wall distance (negative: inside the fluid region).
  void measure(double& minGap, double& maxWall) {
    std::vector<Vec3> f(x_.size());
    minGap_ = 1e300;
    maxWall_ = -1e300;
    forcesAndViolation(f, /*measureOnly=*/true);
    minGap = minGap_;
    maxWall = maxWall_;
  }

 private:
  void cellForce(const Vec3* x, Vec3* f) const {
    std::fill(f, f + nv_, Vec3::Zero());
    forces::CellGeometry g;
    g.compute(population_->mesh(), x);
    for (const auto& t : terms_) t->cellForces(g, x, nullptr, 0, 0, 0, f);
  }

  // Forces on every vertex (membrane terms, contact and wall repulsion) and the worst violation
  // of the gaps; with measureOnly, only the smallest gap and largest wall distance are recorded
  // (for every pair within reach, not only violating ones).
  double forcesAndViolation(std::vector<Vec3>& f, bool measureOnly = false) {
    const int n = cells();
    if (!measureOnly) {
      // a term's error (a spring stretched to its maximum length) is carried out of the threads
      ParallelFailure failure;
#pragma omp parallel for schedule(static) num_threads(s_.threads)
      for (int c = 0; c < n; ++c) {
        thread_local forces::CellGeometry g;
        std::fill(f.begin() + c * nv_, f.begin() + (c + 1) * nv_, Vec3::Zero());
        failure.run([&] {
          g.compute(population_->mesh(), &x_[c * nv_]);
          for (const auto& t : terms_)
            t->cellForces(g, &x_[c * nv_], nullptr, c, 0, 0, &f[c * nv_]);
        });
      }
      try {
        failure.rethrow();
      } catch (const std::exception& e) {
        fail("pack_cells: ", e.what());
      }
    }
    // a grid of bins at least the gap wide (and the measuring reach) over the box
    // the repulsion reaches 10% beyond the gaps, so that its balance with the membranes' forces
    // in a tight packing is reached with the gaps themselves kept
    const double push = 1.1 * gap_, wallPush = 1.1 * s_.wallGap;
    const double reach = measureOnly ? std::max(2 * s_.gap, 1.0) : push;
    std::array<int, 3> bins;
    for (int a = 0; a < 3; ++a)
      bins[a] = std::max(1, static_cast<int>(s_.box[a] / std::max(reach, 1e-3)));
    const int total = bins[0] * bins[1] * bins[2];
    const int count = static_cast<int>(x_.size());
    auto& head = head_;
    auto& next = next_;
    auto& binOf = binOf_;
    auto& wrapped = wrapped_;
    head.assign(total, -1);
    next.assign(count, -1);
    binOf.resize(count);
    wrapped.resize(count);
    fext_.resize(count);
    for (int k = 0; k < count; ++k) {
      wrapped[k] = wrap(x_[k]);
      int idx[3];
      for (int a = 0; a < 3; ++a)
        idx[a] = std::clamp(static_cast<int>(wrapped[k][a] / s_.box[a] * bins[a]), 0, bins[a] - 1);
      binOf[k] = (idx[0] * bins[1] + idx[1]) * bins[2] + idx[2];
    }
    // insertion in reverse keeps each bin's list in increasing index order
    for (int k = count - 1; k >= 0; --k) {
      next[k] = head[binOf[k]];
      head[binOf[k]] = k;
    }
    double worst = 0, minGap = std::numeric_limits<double>::infinity(),
           maxWall = -std::numeric_limits<double>::infinity();
#pragma omp parallel for schedule(static) num_threads(s_.threads) reduction(max               \
                                                                            : worst, maxWall) \
    reduction(min                                                                             \
              : minGap)
    for (int k = 0; k < count; ++k) {
      const int cell = k / nv_;
      const int b = binOf[k];
      const int bi = b / (bins[1] * bins[2]), bj = (b / bins[2]) % bins[1], bk = b % bins[2];
      int neighbours[27], m = 0;
      for (int di = -1; di <= 1; ++di)
        for (int dj = -1; dj <= 1; ++dj)
          for (int dk = -1; dk <= 1; ++dk) {
            const int i = (bi + di + bins[0]) % bins[0], j = (bj + dj + bins[1]) % bins[1],
                      l = (bk + dk + bins[2]) % bins[2];
            if ((!s_.periodic[0] && bi + di != i) || (!s_.periodic[1] && bj + dj != j) ||
                (!s_.periodic[2] && bk + dk != l))
              continue;
            neighbours[m++] = (i * bins[1] + j) * bins[2] + l;
          }
      std::sort(neighbours, neighbours + m);
      m = static_cast<int>(std::unique(neighbours, neighbours + m) - neighbours);
      Vec3 fk = Vec3::Zero();
      for (int q = 0; q < m; ++q)
        for (int j = head[neighbours[q]]; j >= 0; j = next[j]) {
          if (j / nv_ == cell) continue;
          const Vec3 d = separation(wrapped[j], wrapped[k]);  // from j to k
          const double r2 = d.squaredNorm();
          if (r2 >= reach * reach) continue;
          const double r = std::sqrt(r2);
          minGap = std::min(minGap, r);
          if (r < s_.gap) worst = std::max(worst, s_.gap - r);
          if (r < push && r > 1e-12) fk += repulsion_ * (push - r) / r * d;
        }
      if (s_.shape) {
        const double dw = s_.shape->distance({wrapped[k].x(), wrapped[k].y(), wrapped[k].z()});
        maxWall = std::max(maxWall, dw);
        if (dw > -s_.wallGap) worst = std::max(worst, dw + s_.wallGap);
        if (dw > -wallPush) fk -= repulsion_ * (dw + wallPush) * wallNormal(wrapped[k], dw);
      }
      if (!measureOnly) {
        f[k] += fk;
        fext_[k] = fk;
      }
    }
    minGap_ = minGap;
    maxWall_ = maxWall;
    return worst;
  }

  // The gap the repulsion keeps: the one asked for, and at least 0.8 of the mean edge length at
  // this size, so that no vertex slips through another membrane between its vertices (a vertex
  // at a triangle's centre is 0.58 edge lengths from its corners; two crossing edges' ends are
  // within 0.71 edge lengths of each other).
  void setGap(double scale) {
    gap_ = std::max(s_.gap, 0.8 * scale * s_.mesh.edgeLengths().mean);
  }

  const PackingSetup& s_;
  double gap_ = 0;
  int nv_;
  std::vector<Vec3> x_;
  std::shared_ptr<MembranePopulation> population_;
  std::vector<std::unique_ptr<forces::MembraneForce>> terms_;
  double repulsion_ = 0, mobility_ = 0;
  std::vector<Vec3> f_, fext_, wrapped_;  // forces, the contacts' part, wrapped positions
  std::vector<int> head_, next_, binOf_;  // the bins of the contact search
  double minGap_ = 0, maxWall_ = 0;
};

}  // namespace

PackingResult packCells(const PackingSetup& s) {
  // everything checked before any work
  for (int a = 0; a < 3; ++a)
    if (!(s.box[a] > 0)) fail("pack_cells: box lengths must be positive, got ", s.box[a]);
  if (s.mesh.vertexCount() < 4)
    fail("pack_cells: the mesh has no cell (", s.mesh.vertexCount(), " vertices)");
  const double meshVolume = s.mesh.volume();
  if (!(meshVolume > 0))
    fail("pack_cells: the mesh encloses no volume (", meshVolume, "): is it closed and outward?");
  if (s.count < 0) fail("pack_cells: count must be >= 0, got ", s.count);
  if (s.count == 0 && !(s.hematocrit > 0 && s.hematocrit < 1))
    fail("pack_cells: hematocrit must be in (0, 1), got ", s.hematocrit, " (or give a count)");
  if (s.count > 0 && s.hematocrit != 0) fail("pack_cells: give a hematocrit or a count, not both");
  if (!(s.gap >= 0) || !(s.wallGap >= 0))
    fail("pack_cells: gap and wall_gap must be >= 0, got ", s.gap, ", ", s.wallGap);
  if (!(s.startScale > 0 && s.startScale <= 1))
    fail("pack_cells: start_scale must be in (0, 1], got ", s.startScale);
  if (!(s.scaleStep > 0 && s.scaleStep <= 0.5))
    fail("pack_cells: scale_step must be in (0, 0.5], got ", s.scaleStep);
  if (s.stageIterations < 1 || s.finalIterations < 1)
    fail("pack_cells: iteration limits must be >= 1");
  if (s.threads < 1) fail("pack_cells: threads must be >= 1, got ", s.threads);
  if (!(s.parameters.kBT > 0) || !(s.parameters.mu0 > 0))
    fail("pack_cells: parameters need the cell model (kBT, mu0, ... from hd.rbc_parameters)");

  PackingResult r;
  r.fluidVolume = s.shape ? fluidVolume(*s.shape, s.box) : s.box[0] * s.box[1] * s.box[2];
  if (!(r.fluidVolume > 0)) fail("pack_cells: the shape leaves no fluid in the box");
  r.cellVolume = s.parameters.volume0 > 0 ? s.parameters.volume0 : meshVolume;
  r.requested =
      s.count > 0
          ? s.count
          : std::max(1, static_cast<int>(std::lround(s.hematocrit * r.fluidVolume / r.cellVolume)));
  r.targetHematocrit = s.count > 0 ? s.count * r.cellVolume / r.fluidVolume : s.hematocrit;

  Packer packer(s);
  // placement at the start size, smaller when the cells do not fit
  double scale = s.startScale;
  int placed = 0;
  for (int tries = 0; tries < 6; ++tries) {
    placed = packer.place(r.requested, scale, 4000);
    if (placed == r.requested) break;
    scale *= 0.8;
  }
  r.placed = placed;
  if (placed < r.requested) {
    r.message = "only " + std::to_string(placed) + " of " + std::to_string(r.requested) +
                " cells could be placed at size " + std::to_string(scale);
  }
  // growth: each stage scales the cells to the next size and relaxes them there
  const double tolerance = 0.02 * std::max(s.gap, 0.05);
  double worst = 0;
  while (true) {
    packer.setScale(scale);
    const bool last = scale >= 1;
    worst = packer.relax(last ? s.finalIterations : s.stageIterations, last ? 200 : 10,
                         last ? tolerance / 2 : tolerance, r.iterations);
    if (s.progress) s.progress(scale, r.iterations, worst);
    if (last) break;
    const double next = std::min(1.0, scale + s.scaleStep);
    packer.grow(next / scale);
    scale = next;
  }
  r.scale = scale;
  double maxWall = 0;
  packer.measure(r.minGap, maxWall);
  r.minWallDistance = -maxWall;
  r.verticesInsideOthers = packer.verticesInsideOthers();
  const auto& x = packer.positions();
  const int nv = s.mesh.vertexCount();
  double volume = 0;
  for (int c = 0; c < packer.cells(); ++c) {
    std::vector<Vec3> cell(x.begin() + c * nv, x.begin() + (c + 1) * nv);
    volume += s.mesh.withVertices(cell).volume();
    r.centers.push_back(packer.wrap(packer.centroid(c)));
  }
  for (const auto& y : x) r.positions.push_back(packer.wrap(y));
  r.hematocrit = r.placed * r.cellVolume / r.fluidVolume;
  r.measuredHematocrit = volume / r.fluidVolume;
  const bool gapsKept = (r.placed < 2 || r.minGap >= 0.98 * s.gap) &&
                        (!s.shape || r.minWallDistance >= 0.98 * s.wallGap);
  r.complete = r.placed == r.requested && gapsKept && r.verticesInsideOthers == 0;
  if (r.message.empty() && !gapsKept)
    r.message =
        "the gaps were not reached at full size (worst violation " + std::to_string(worst) + ")";
  if (r.message.empty() && r.verticesInsideOthers > 0)
    r.message = std::to_string(r.verticesInsideOthers) +
                " vertices ended inside other cells (membranes crossed)";
  return r;
}

}  // namespace hemo::cells
