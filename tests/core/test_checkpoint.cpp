// HDF5 checkpoints: N + N steps through a checkpoint equal 2N steps bitwise (fluid and a
// membrane; a channel with image-velocity walls), and every kind of bad file is a clear error.
#include <doctest/doctest.h>
#include <hdf5.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/base/error.hpp"
#include "core/cells/cell_assembly.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/io/checkpoint.hpp"
#include "core/mesh/generators.hpp"
#include "core/system/simulation.hpp"
#include "core/walls/wall.hpp"

using namespace hemo;

namespace {
std::string dir() {
  auto d = std::filesystem::temp_directory_path() / "hemodpd_test_checkpoint";
  std::filesystem::create_directories(d);
  return d.string();
}

// the same set-up every time: fluid, a cell, all forces
std::unique_ptr<system::Simulation> setUp(int threads, int extraSpecies = 0) {
  Params p;
  p.set("box", std::vector<double>{10, 10, 10});
  p.set("dt", 0.005);
  p.set("seed", 42.0);
  p.set("threads", double(threads));
  auto sim = std::make_unique<system::Simulation>(p);
  int w = sim->addSpecies("water", 1), m = sim->addSpecies("membrane", 1);
  for (int k = 0; k < extraSpecies; ++k) sim->addSpecies("extra" + std::to_string(k), 1);
  Params fill;
  fill.set("density", 3.0);
  fill.set("kBT", 0.1);
  sim->fill(w, fill);
  sim->dpd().set(w, w, forces::DpdCoefficients::make(4, 30, 0.1, 1.0, 0.25));
  sim->dpd().set(w, m, forces::DpdCoefficients::make(4, 10, 0.1, 1.0, 0.25));
  auto cell = mesh::biconcave(100, mesh::BiconcaveShape{3.0}, 30);
  // one cell with all four membrane terms (as sim:add_cells makes it)
  cells::CellSetup setup;
  setup.name = "rbc";
  setup.mesh = cell;
  setup.species = m;
  setup.centers = {cell.centroid() + cells::Vec3(5, 5, 5)};
  cells::RbcParameters& q = setup.parameters;
  q.kBT = 0.1;
  q.mu0 = 20;
  q.x0 = 1 / 2.2;
  q.n = 2;
  q.kb = 1.0;
  q.kd = 50;
  q.ka = 500;
  q.kv = 500;
  q.gammaT = 3;
  q.gammaC = 1;
  cells::addCells(*sim, setup);
  return sim;
}
}  // namespace

TEST_CASE("N + N steps through a checkpoint equal 2N steps, bitwise") {
  const std::string path = dir() + "/middle.h5";
  auto a = setUp(2);
  a->run(150);
  io::writeCheckpoint(path, *a);
  a->run(150);

  auto b = setUp(2);
  io::readCheckpoint(path, *b);
  CHECK(b->step() == 150);
  b->run(150);
  CHECK(b->step() == 300);
  CHECK(b->time() == a->time());
  CHECK(b->positions(-1) == a->positions(-1));
  CHECK(b->velocities(-1) == a->velocities(-1));
  // and with one thread, since the order of the force sums does not depend on threads
  auto c = setUp(1);
  io::readCheckpoint(path, *c);
  c->run(150);
  CHECK(c->positions(-1) == a->positions(-1));
}

namespace {
// a Groot-Warren fluid between the plates of a wall with image velocities, driven along x
std::unique_ptr<system::Simulation> channelSetUp(int threads, bool images = true,
                                                 double wallVelocity = 0) {
  Params p;
  p.set("box", std::vector<double>{6, 6, 8});
  p.set("dt", 0.01);
  p.set("seed", 9.0);
  p.set("threads", double(threads));
  auto sim = std::make_unique<system::Simulation>(p);
  const int f = sim->addSpecies("fluid", 1);
  sim->dpd().set(f, f, forces::DpdCoefficients::make(25, 4.5, 1, 1, 1));
  walls::WallSetup w;
  w.shape = std::make_shared<walls::Channel>(2, 1.5, 6.5);
  w.fluid = f;
  w.density = 3;
  w.equilibrate = 100;
  w.imageVelocities = images;
  w.velocity = {wallVelocity, 0, 0};
  walls::Wall::add(*sim, w);
  Params fill;
  fill.set("density", 3.0);
  fill.set("kBT", 1.0);
  sim->fill(f, fill);
  sim->setBodyForce(f, {0.1, 0, 0});
  return sim;
}

std::array<double, 3> wallForce(system::Simulation& sim) {
  return std::dynamic_pointer_cast<walls::Wall>(sim.boundaries()[0])->meanForce();
}
}  // namespace

TEST_CASE("a channel with walls through a checkpoint equals the run, bitwise") {
  // the walls' image-velocity means and force sums are in the checkpoint: without them the
  // restarted run would mirror a flow it has not sampled and drift apart
  const std::string path = dir() + "/walls.h5";
  auto a = channelSetUp(2);
  a->run(300);
  io::writeCheckpoint(path, *a);
  a->run(200);

  auto b = channelSetUp(2);
  io::readCheckpoint(path, *b);
  b->run(200);
  CHECK(b->positions(-1) == a->positions(-1));
  CHECK(b->velocities(-1) == a->velocities(-1));
  CHECK(wallForce(*b) == wallForce(*a));
  auto c = channelSetUp(1);
  io::readCheckpoint(path, *c);
  c->run(200);
  CHECK(c->positions(-1) == a->positions(-1));
  // a moving wall (its particles change cells, so their entries are not cached)
  const std::string movingPath = dir() + "/moving_walls.h5";
  auto m = channelSetUp(2, true, 0.5);
  m->run(300);
  io::writeCheckpoint(movingPath, *m);
  m->run(200);
  auto n = channelSetUp(1, true, 0.5);
  io::readCheckpoint(movingPath, *n);
  n->run(200);
  CHECK(n->positions(-1) == m->positions(-1));
  CHECK(wallForce(*n) == wallForce(*m));

  // a wall without image velocities is another wall: an error, and nothing changes
  auto plain = channelSetUp(1, false);
  const auto before = plain->positions(-1);
  CHECK_THROWS_WITH_AS(io::readCheckpoint(path, *plain),
                       doctest::Contains("add the same walls in the same order"), Error);
  CHECK(plain->positions(-1) == before);
  CHECK(plain->step() == 0);

  // a malformed wall state (the image table cut short): an error, and nothing changes
  const std::string cut = dir() + "/walls_cut.h5";
  std::filesystem::copy_file(path, cut, std::filesystem::copy_options::overwrite_existing);
  {
    hid_t file = H5Fopen(cut.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(file >= 0);
    hid_t group = H5Gopen2(file, "boundaries", H5P_DEFAULT);
    CHECK(H5Ldelete(group, "integers_0", H5P_DEFAULT) >= 0);
    const std::vector<int64_t> shortState{1, 0, 0, 1, 40, 4, 7};
    hsize_t dims[1] = {shortState.size()};
    hid_t space = H5Screate_simple(1, dims, nullptr);
    hid_t set = H5Dcreate2(group, "integers_0", H5T_NATIVE_INT64, space, H5P_DEFAULT, H5P_DEFAULT,
                           H5P_DEFAULT);
    CHECK(H5Dwrite(set, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, shortState.data()) >= 0);
    H5Dclose(set);
    H5Sclose(space);
    H5Gclose(group);
    H5Fclose(file);
  }
  auto e = channelSetUp(1);
  e->run(10);
  const auto eBefore = e->positions(-1);
  const auto eForce = wallForce(*e);
  CHECK_THROWS_WITH_AS(io::readCheckpoint(cut, *e), doctest::Contains("malformed"), Error);
  CHECK(e->positions(-1) == eBefore);
  CHECK(e->step() == 10);
  CHECK(wallForce(*e) == eForce);

  // a checkpoint without the walls' state (as written before it was kept) still restores: the
  // walls keep their own (no means yet in a set-up just rebuilt), so the run is no longer
  // bitwise the same
  const std::string old = dir() + "/walls_old.h5";
  std::filesystem::copy_file(path, old, std::filesystem::copy_options::overwrite_existing);
  {
    hid_t file = H5Fopen(old.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(file >= 0);
    CHECK(H5Ldelete(file, "boundaries", H5P_DEFAULT) >= 0);
    // and as a version 1 file: no digest (nor dataset checksums, which a reader need not see)
    CHECK(H5Adelete(file, "digest") >= 0);
    hid_t version = H5Aopen(file, "format_version", H5P_DEFAULT);
    const int32_t one = 1;
    CHECK(H5Awrite(version, H5T_NATIVE_INT32, &one) >= 0);
    H5Aclose(version);
    H5Fclose(file);
  }
  auto d = channelSetUp(1);
  io::readCheckpoint(old, *d);
  // the same deletion in a version 2 file is damage: its digest no longer matches
  const std::string cutPath = dir() + "/walls_cut.h5";
  std::filesystem::copy_file(path, cutPath, std::filesystem::copy_options::overwrite_existing);
  {
    hid_t file = H5Fopen(cutPath.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(file >= 0);
    CHECK(H5Ldelete(file, "boundaries", H5P_DEFAULT) >= 0);
    H5Fclose(file);
  }
  auto damaged = channelSetUp(1);
  CHECK_THROWS_WITH_AS(io::readCheckpoint(cutPath, *damaged),
                       doctest::Contains("do not match their digest"), Error);
  CHECK(d->step() == 300);
  d->run(200);
  CHECK(d->positions(-1) != a->positions(-1));
}

TEST_CASE("bad checkpoints: missing, truncated, corrupted, foreign, mismatched") {
  const std::string good = dir() + "/good.h5";
  auto a = setUp(1);
  a->run(5);
  io::writeCheckpoint(good, *a);
  auto expect = [&](const std::string& path, const char* what, int extra = 0) {
    auto s = setUp(1, extra);
    CHECK_THROWS_WITH_AS(io::readCheckpoint(path, *s), doctest::Contains(what), Error);
  };
  expect(dir() + "/none.h5", "no checkpoint file");
  // truncated: the first half of a good file
  const std::string cut = dir() + "/cut.h5";
  {
    std::ifstream in(good, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    std::string corrupted = bytes;
    for (size_t k = 0; k < 64; ++k) corrupted[k] = static_cast<char>(k * 7);
    std::ofstream(dir() + "/corrupt.h5", std::ios::binary) << corrupted;
  }
  expect(cut, "truncated");
  expect(dir() + "/corrupt.h5", "not an HDF5 file");
  std::ofstream(dir() + "/text.h5") << "not hdf5 at all\n";
  expect(dir() + "/text.h5", "not an HDF5 file");
  expect(good, "species", 1);  // a set-up with one more species
  // a set-up that holds more particles takes the file's: they replace its own
  auto more = setUp(1);
  Params fill;
  fill.set("count", 10.0);
  fill.set("kBT", 0.1);
  more->fill(0, fill);
  REQUIRE(more->count() == 3110);
  CHECK_NOTHROW(io::readCheckpoint(good, *more));
  CHECK(more->count() == 3100);
  // nothing half-written stays behind, and a good file still reads
  for (const auto& e : std::filesystem::directory_iterator(dir()))
    CHECK(e.path().string().find(".tmp.") == std::string::npos);
  auto ok = setUp(1);
  CHECK_NOTHROW(io::readCheckpoint(good, *ok));
}

namespace {
// Whether two simulations hold the same state: every saved particle field, step and time.
bool sameState(const system::Simulation& x, const system::Simulation& y) {
  if (x.step() != y.step() || x.time() != y.time() || x.count() != y.count()) return false;
  const auto& p = x.particles();
  const auto& q = y.particles();
  return p.pos == q.pos && p.vel == q.vel && p.force == q.force && p.image == q.image &&
         p.id == q.id && p.species == q.species;
}
}  // namespace

TEST_CASE("damaged checkpoints are refused: 300 mutations, none restores into another state") {
  const std::string good = dir() + "/fuzz_good.h5", bad = dir() + "/fuzz_bad.h5";
  auto a = setUp(1);
  a->run(5);
  io::writeCheckpoint(good, *a);
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign((std::istreambuf_iterator<char>(in)), {});
  }
  auto b = setUp(1);
  io::readCheckpoint(good, *b);
  REQUIRE(sameState(*a, *b));
  std::mt19937_64 rng(2026);
  int refused = 0, harmless = 0, wrong = 0;
  double slowest = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::string damaged = bytes;
    const int kind = trial % 3;
    if (kind == 0) {  // a few bytes overwritten anywhere
      const size_t at = rng() % damaged.size(), count = 1 + rng() % 8;
      for (size_t k = at; k < std::min(damaged.size(), at + count); ++k)
        damaged[k] = static_cast<char>(rng());
    } else if (kind == 1) {  // truncated anywhere
      damaged.resize(rng() % damaged.size());
    } else {  // a block of 64 bytes zeroed
      const size_t at = rng() % damaged.size();
      for (size_t k = at; k < std::min(damaged.size(), at + 64); ++k) damaged[k] = 0;
    }
    std::ofstream(bad, std::ios::binary | std::ios::trunc) << damaged;
    const auto started = std::chrono::steady_clock::now();
    bool restored = true;
    try {
      io::readCheckpoint(bad, *b);
    } catch (const Error&) {
      restored = false;
    }
    slowest = std::max(
        slowest, std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
    // refused or restored, the simulation holds the good state: a refusal changes nothing, and a
    // restore is only harmless where the damage hit bytes no value depends on
    if (!sameState(*a, *b)) {
      ++wrong;
      io::readCheckpoint(good, *b);
    }
    (restored ? harmless : refused)++;
  }
  MESSAGE("refused ", refused, ", restored unchanged ", harmless, ", slowest ", slowest, " s");
  CHECK(wrong == 0);
  CHECK(refused > 250);
  CHECK(slowest < 5.0);  // a hang guard, not a timing: a restore here takes milliseconds
}
