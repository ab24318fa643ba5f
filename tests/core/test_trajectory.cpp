// HDF5 trajectories read back (by our reader and by HDF5 itself), the XDMF sidecar parsed as XML
// and checked against the HDF5 file, and every kind of bad file a clear error.
#include <doctest/doctest.h>
#include <hdf5.h>
#include <vtkNew.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/base/error.hpp"
#include "core/cells/cell_assembly.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/io/checkpoint.hpp"
#include "core/io/trajectory.hpp"
#include "core/mesh/generators.hpp"
#include "core/system/simulation.hpp"
#include "tests/relative_tolerance.hpp"

using hemo::testing::within;

using namespace hemo;

namespace {
std::string dir() {
  auto d = std::filesystem::temp_directory_path() / "hemodpd_test_trajectory";
  std::filesystem::create_directories(d);
  return d.string();
}

struct Setup {
  std::unique_ptr<system::Simulation> sim;
  std::shared_ptr<cells::MembranePopulation> pop;
  int water = 0, membrane = 0;
};

// fluid and two cells, one of them across the periodic boundary
Setup setUp() {
  Params p;
  p.set("box", std::vector<double>{10, 10, 10});
  p.set("dt", 0.005);
  p.set("seed", 5.0);
  p.set("threads", 1.0);
  Setup s;
  s.sim = std::make_unique<system::Simulation>(p);
  s.water = s.sim->addSpecies("water", 1);
  s.membrane = s.sim->addSpecies("membrane", 1);
  Params fill;
  fill.set("count", 800.0);
  fill.set("kBT", 0.5);
  s.sim->fill(s.water, fill);
  s.sim->dpd().set(s.water, s.water, forces::DpdCoefficients::make(25, 4.5, 0.5, 1.0, 1.0));
  auto cell = mesh::biconcave(100, mesh::BiconcaveShape{3.0}, 30);
  // two cells, one across the periodic boundary, no membrane forces
  cells::CellSetup setup;
  setup.name = "rbc";
  setup.mesh = cell;
  setup.species = s.membrane;
  setup.terms = {};
  for (double cx : {0.5, 5.0}) setup.centers.push_back(cell.centroid() + cells::Vec3(cx, 5, 5));
  s.pop = cells::addCells(*s.sim, setup);
  return s;
}

// the dimensions of a dataset "file.h5:/group/name", read with HDF5 itself
std::vector<hsize_t> datasetDims(const std::string& folder, const std::string& reference) {
  const auto colon = reference.find(':');
  REQUIRE(colon != std::string::npos);
  const std::string file = folder + "/" + reference.substr(0, colon), name = reference.substr(colon + 1);
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  hid_t set = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  REQUIRE(set >= 0);
  hid_t space = H5Dget_space(set);
  hsize_t dims[2] = {0, 0};
  const int rank = H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Sclose(space);
  H5Dclose(set);
  H5Fclose(f);
  return std::vector<hsize_t>(dims, dims + rank);
}

std::string trimmed(const char* text) {
  std::string s = text ? text : "";
  const auto a = s.find_first_not_of(" \n\t"), b = s.find_last_not_of(" \n\t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// every DataItem of every frame of an XDMF file points at a dataset of the stated dimensions
int checkXdmf(const std::string& xdmf, const std::vector<double>& times) {
  vtkNew<vtkXMLDataParser> parser;
  parser->SetFileName(xdmf.c_str());
  REQUIRE(parser->Parse() == 1);
  vtkXMLDataElement* root = parser->GetRootElement();
  REQUIRE(std::string(root->GetName()) == "Xdmf");
  vtkXMLDataElement* series = root->FindNestedElementWithName("Domain")->FindNestedElementWithName("Grid");
  REQUIRE(series);
  CHECK(std::string(series->GetAttribute("CollectionType")) == "Temporal");
  REQUIRE(series->GetNumberOfNestedElements() == static_cast<int>(times.size()));
  const std::string folder = std::filesystem::path(xdmf).parent_path().string();
  int items = 0;
  for (int k = 0; k < series->GetNumberOfNestedElements(); ++k) {
    vtkXMLDataElement* grid = series->GetNestedElement(k);
    CHECK(std::stod(grid->FindNestedElementWithName("Time")->GetAttribute("Value")) ==
          within(times[k], 1e-10));
    for (int e = 0; e < grid->GetNumberOfNestedElements(); ++e) {
      vtkXMLDataElement* part = grid->GetNestedElement(e);
      vtkXMLDataElement* item = part->FindNestedElementWithName("DataItem");
      if (!item) continue;
      std::istringstream dims(item->GetAttribute("Dimensions"));
      std::vector<hsize_t> stated;
      for (hsize_t d; dims >> d;) stated.push_back(d);
      CHECK(datasetDims(folder, trimmed(item->GetCharacterData())) == stated);
      ++items;
    }
  }
  return items;
}
}  // namespace

TEST_CASE("a particle trajectory holds the chosen fields of every frame, ordered by id") {
  auto s = setUp();
  const std::string path = dir() + "/fluid.h5";
  io::TrajectoryWriter writer(path, *s.sim, {"velocity", "force", "unwrapped", "species", "id"}, {s.water},
                              nullptr);
  std::vector<std::vector<double>> positions, velocities, unwrapped;
  std::vector<double> times;
  s.sim->prepare();
  for (int frame = 0; frame < 3; ++frame) {
    s.sim->run(40);
    writer.write(*s.sim);
    positions.push_back(s.sim->positions(s.water));
    velocities.push_back(s.sim->velocities(s.water));
    unwrapped.push_back(s.sim->positions(s.water, true));
    times.push_back(s.sim->time());
  }
  CHECK(writer.frames() == 3);
  io::TrajectoryFile file(path);
  REQUIRE(file.frames() == 3);
  CHECK(file.content() == "particles");
  CHECK(file.speciesNames() == std::vector<std::string>{"water"});
  CHECK(file.fields() == std::vector<std::string>{"position", "velocity", "force", "unwrapped", "species", "id"});
  CHECK(file.box() == std::vector<double>{10, 10, 10});
  for (int k = 0; k < 3; ++k) {
    CHECK(file.step(k) == 40 * (k + 1));
    CHECK(file.time(k) == times[k]);
    CHECK(file.count(k) == 800);
    CHECK(file.read(k, "position") == positions[k]);
    CHECK(file.read(k, "velocity") == velocities[k]);
    CHECK(file.read(k, "unwrapped") == unwrapped[k]);
    auto ids = file.read(k, "id");
    for (size_t i = 1; i < ids.size(); ++i) CHECK(ids[i] > ids[i - 1]);
    for (double sp : file.read(k, "species")) CHECK(sp == s.water);
  }
  // particles crossed the box in 120 steps at kBT = 0.5: the unwrapped field differs somewhere
  CHECK(file.read(2, "unwrapped") != file.read(2, "position"));
  // the sidecar: one grid per frame, geometry and five attributes, each pointing at a dataset
  CHECK(checkXdmf(writer.xdmfPath(), times) == 3 * 6);
  // nothing half-written stays behind
  for (const auto& e : std::filesystem::directory_iterator(dir()))
    CHECK(e.path().string().find(".tmp.") == std::string::npos);
}

TEST_CASE("a cell trajectory holds unwrapped cells and their triangles") {
  auto s = setUp();
  const std::string path = dir() + "/cells.h5";
  io::TrajectoryWriter writer(path, *s.sim, {"velocity", "cell_id", "body"}, {}, s.pop);
  s.sim->prepare();
  writer.write(*s.sim);
  io::TrajectoryFile file(path);
  REQUIRE(file.frames() == 1);
  CHECK(file.content() == "cells");
  CHECK(file.speciesNames() == std::vector<std::string>{"membrane"});
  REQUIRE(file.count(0) == 200);
  auto x = file.read(0, "position");
  auto cellId = file.read(0, "cell_id");
  // the particles' own body field (their cell, numbered over all populations) comes from the
  // field list: here the same as cell_id
  CHECK(file.read(0, "body") == cellId);
  const auto& mesh = s.pop->mesh();
  for (int c = 0; c < 2; ++c) {
    // each cell whole (no vertex split across the boundary): its extent is the cell's, 3 along x
    double lo = 1e9, hi = -1e9;
    for (int v = 0; v < 100; ++v) {
      CHECK(cellId[100 * c + v] == c);
      lo = std::min(lo, x[3 * (100 * c + v)]);
      hi = std::max(hi, x[3 * (100 * c + v)]);
      // the vertex matches the mesh's shape shifted to the cell's centre
      const double cx = c == 0 ? 0.5 : 5.0;
      CHECK(std::abs(std::remainder(x[3 * (100 * c + v)] - mesh.vertices()[v].x() - cx, 10.0)) < 1e-9);
      CHECK(x[3 * (100 * c + v) + 1] - mesh.vertices()[v].y() == doctest::Approx(5));
    }
    CHECK(hi - lo == within(3.0, 0.02));
  }
  auto t = file.triangles(0);
  REQUIRE(t.size() == 3 * 2 * mesh.triangles().size());
  for (size_t k = 0; k < mesh.triangles().size(); ++k)
    for (int a = 0; a < 3; ++a) {
      CHECK(t[3 * k + a] == mesh.triangles()[k][a]);
      CHECK(t[3 * (k + mesh.triangles().size()) + a] == mesh.triangles()[k][a] + 100);
    }
  CHECK(checkXdmf(writer.xdmfPath(), {s.sim->time()}) == 1 + 1 + 3);  // topology, geometry, 3 fields
}

TEST_CASE("bad trajectories and bad requests are clear errors") {
  auto s = setUp();
  const std::string good = dir() + "/good.h5";
  {
    io::TrajectoryWriter writer(good, *s.sim, {"velocity"}, {s.water}, nullptr);
    s.sim->prepare();
    writer.write(*s.sim);
  }
  auto expect = [](const std::string& path, const char* what) {
    CHECK_THROWS_WITH_AS(io::TrajectoryFile{path}, doctest::Contains(what), Error);
  };
  expect(dir() + "/none.h5", "no trajectory file");
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign((std::istreambuf_iterator<char>(in)), {});
  }
  std::ofstream(dir() + "/cut.h5", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  expect(dir() + "/cut.h5", "truncated");
  std::ofstream(dir() + "/text.h5") << "plain text\n";
  expect(dir() + "/text.h5", "not an HDF5 file");
  io::writeCheckpoint(dir() + "/checkpoint.h5", *s.sim);
  expect(dir() + "/checkpoint.h5", "not a hemodpd trajectory");
  io::TrajectoryFile file(good);
  CHECK_THROWS_WITH_AS(file.read(1, "position"), doctest::Contains("no frame 1"), Error);
  CHECK_THROWS_WITH_AS(file.read(0, "force"), doctest::Contains("no field 'force'"), Error);
  CHECK_THROWS_WITH_AS(file.triangles(0), doctest::Contains("no triangles"), Error);
  CHECK_THROWS_WITH_AS(io::TrajectoryWriter(good, *s.sim, {"speed"}, {}, nullptr),
                       doctest::Contains("unknown field 'speed'"), Error);
  CHECK_THROWS_WITH_AS(io::TrajectoryWriter(good, *s.sim, {"cell_id"}, {}, nullptr),
                       doctest::Contains("only for cells"), Error);
  // the refused writers left the good file as it was
  CHECK(io::TrajectoryFile(good).frames() == 1);
}
