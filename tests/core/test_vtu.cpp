// VTU/PVD output read back with VTK's own reader: counts and field values.
#include <doctest/doctest.h>
#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/cells/cell_assembly.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/io/vtu_writer.hpp"
#include "core/mesh/generators.hpp"
#include "core/system/simulation.hpp"

using namespace hemo;

namespace {
std::string folder() {
  auto dir = std::filesystem::temp_directory_path() / "hemodpd_test_vtu";
  std::filesystem::remove_all(dir);
  return dir.string();
}

vtkSmartPointer<vtkUnstructuredGrid> read(const std::string& path) {
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  return reader->GetOutput();
}
}  // namespace

TEST_CASE("particles and membranes written as VTU read back with their fields") {
  Params p;
  p.set("box", std::vector<double>{12, 12, 12});
  p.set("threads", 1.0);
  system::Simulation sim(p);
  int w = sim.addSpecies("water", 1), m = sim.addSpecies("membrane", 1);
  Params fill;
  fill.set("count", 500.0);
  fill.set("kBT", 1.0);
  sim.fill(w, fill);
  auto cell = mesh::biconcave(100, mesh::BiconcaveShape{}, 20);
  cells::CellSetup setup;
  setup.name = "rbc";
  setup.mesh = cell;
  setup.species = m;
  setup.terms = {};
  for (double cx : {3.0, 9.0}) setup.centers.push_back(cell.centroid() + cells::Vec3(cx, 6, 6));
  auto pop = cells::addCells(sim, setup);
  {
    std::vector<double> v;
    for (size_t k = 0; k < 2 * cell.vertices().size(); ++k) v.insert(v.end(), {0.5, 0, 0});
    sim.setVelocities(m, v);
  }
  const std::string dir = folder();

  io::writeParticlesVtu(dir + "/water.vtu", sim, {w});
  auto grid = read(dir + "/water.vtu");
  REQUIRE(grid->GetNumberOfPoints() == 500);
  CHECK(grid->GetNumberOfCells() == 500);
  auto* velocity = grid->GetPointData()->GetArray("velocity");
  auto* ids = grid->GetPointData()->GetArray("particle_id");
  REQUIRE(velocity);
  REQUIRE(ids);
  CHECK(grid->GetPointData()->GetArray("force"));
  CHECK(grid->GetPointData()->GetArray("species"));
  auto v = sim.velocities(w);
  for (vtkIdType k = 0; k < 500; k += 37) {
    int id = static_cast<int>(ids->GetTuple1(k));
    for (int a = 0; a < 3; ++a) CHECK(velocity->GetComponent(k, a) == v[3 * id + a]);
  }

  io::writeMembranesVtu(dir + "/cells.vtu", sim, *pop);
  auto surface = read(dir + "/cells.vtu");
  CHECK(surface->GetNumberOfPoints() == 200);
  CHECK(surface->GetNumberOfCells() == 2 * cell.triangleCount());
  CHECK(surface->GetCellType(0) == VTK_TRIANGLE);
  CHECK(surface->GetPointData()->GetArray("cell_id")->GetTuple1(150) == 1);
  CHECK(surface->GetPointData()->GetArray("velocity")->GetComponent(7, 0) == 0.5);

  // a series: one file per frame and a .pvd that lists them
  io::VtuSeries series(dir + "/series", "fluid", {w}, nullptr);
  for (int k = 0; k < 3; ++k) {
    sim.run(2);
    series.write(sim);
  }
  std::ifstream pvd(series.pvdPath());
  std::stringstream text;
  text << pvd.rdbuf();
  CHECK(text.str().find("fluid_000000.vtu") != std::string::npos);
  CHECK(text.str().find("fluid_000002.vtu") != std::string::npos);
  CHECK(text.str().find("timestep=\"0.06\"") != std::string::npos);
  CHECK(read(dir + "/series/fluid_000002.vtu")->GetNumberOfPoints() == 500);
  // no temporary files left behind
  for (const auto& entry : std::filesystem::directory_iterator(dir + "/series"))
    CHECK(entry.path().string().find(".tmp") == std::string::npos);
}
