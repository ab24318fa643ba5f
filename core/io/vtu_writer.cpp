#include "core/io/vtu_writer.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "core/base/atomic_file.hpp"
#include "core/base/error.hpp"
#include "core/cells/membrane_population.hpp"
#include "core/parallel/communicator.hpp"
#include "core/system/simulation.hpp"

namespace hemo::io {

namespace {

vtkNew<vtkDoubleArray> vectorArray(const char* name, size_t n) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(static_cast<vtkIdType>(n));
  return a;
}

vtkNew<vtkIntArray> intArray(const char* name, size_t n) {
  vtkNew<vtkIntArray> a;
  a->SetName(name);
  a->SetNumberOfTuples(static_cast<vtkIdType>(n));
  return a;
}

void writeGrid(vtkUnstructuredGrid* grid, const std::string& path) {
  writeThroughTemporary(path, [&](const std::string& tmp) {
    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(grid);
    writer->SetDataModeToBinary();
    writer->SetCompressorTypeToZLib();
    if (writer->Write() != 1) fail("writing '", path, "' failed");
  });
}

}  // namespace

void writeParticlesVtu(const std::string& path, const system::Simulation& sim,
                       const std::vector<int>& species) {
  if (!sim.domain()) return writeParticlesVtu(path, sim.box(), sim.particles(), species);
  const system::Particles all = sim.gatheredOnRoot();
  parallel::onRoot([&] { writeParticlesVtu(path, sim.box(), all, species); });
}

void writeMembranesVtu(const std::string& path, const system::Simulation& sim,
                       const cells::MembranePopulation& pop) {
  if (!sim.domain()) return writeMembranesVtu(path, sim.box(), sim.particles(), pop);
  const system::Particles all = sim.gatheredOnRoot();
  parallel::onRoot([&] { writeMembranesVtu(path, sim.box(), all, pop); });
}

void writeParticlesVtu(const std::string& path, const system::Box& box, const system::Particles& p,
                       const std::vector<int>& species) {
  std::vector<size_t> chosen;
  for (size_t i = 0; i < p.size(); ++i)
    if (species.empty() || std::find(species.begin(), species.end(), p.species[i]) != species.end())
      chosen.push_back(i);
  const size_t n = chosen.size();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(n));
  auto velocity = vectorArray("velocity", n);
  auto force = vectorArray("force", n);
  auto speciesArray = intArray("species", n);
  auto idArray = intArray("particle_id", n);
  vtkNew<vtkCellArray> cells;
  for (size_t k = 0; k < n; ++k) {
    const size_t i = chosen[k];
    double x[3];
    for (int a = 0; a < 3; ++a) {
      x[a] = p.pos[3 * i + a];
      int image = 0;
      box.wrap(a, x[a], image);
    }
    points->SetPoint(static_cast<vtkIdType>(k), x);
    velocity->SetTuple(static_cast<vtkIdType>(k), &p.vel[3 * i]);
    force->SetTuple(static_cast<vtkIdType>(k), &p.force[3 * i]);
    speciesArray->SetValue(static_cast<vtkIdType>(k), p.species[i]);
    idArray->SetValue(static_cast<vtkIdType>(k), static_cast<int>(p.id[i]));
    vtkIdType cell = static_cast<vtkIdType>(k);
    cells->InsertNextCell(1, &cell);
  }
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  grid->SetCells(VTK_VERTEX, cells);
  grid->GetPointData()->AddArray(velocity);
  grid->GetPointData()->AddArray(force);
  grid->GetPointData()->AddArray(speciesArray);
  grid->GetPointData()->AddArray(idArray);
  writeGrid(grid, path);
}

void writeMembranesVtu(const std::string& path, const system::Box& box, const system::Particles& p,
                       const cells::MembranePopulation& pop) {
  const int nv = pop.verticesPerCell(), nc = pop.cellCount();
  const size_t n = size_t(nv) * nc;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(n));
  auto velocity = vectorArray("velocity", n);
  auto force = vectorArray("force", n);
  auto cellId = intArray("cell_id", n);
  auto idArray = intArray("particle_id", n);
  std::vector<mesh::Vec3> x;
  std::vector<uint32_t> index;
  for (int c = 0; c < nc; ++c) {
    pop.gather(c, box, p, x, nullptr, index);
    for (int k = 0; k < nv; ++k) {
      const vtkIdType at = static_cast<vtkIdType>(size_t(c) * nv + k);
      points->SetPoint(at, x[k].data());
      velocity->SetTuple(at, &p.vel[3 * size_t(index[k])]);
      force->SetTuple(at, &p.force[3 * size_t(index[k])]);
      cellId->SetValue(at, c);
      idArray->SetValue(at, static_cast<int>(p.id[index[k]]));
    }
  }
  vtkNew<vtkCellArray> triangles;
  for (int c = 0; c < nc; ++c)
    for (const auto& t : pop.mesh().triangles()) {
      vtkIdType ids[3];
      for (int a = 0; a < 3; ++a) ids[a] = static_cast<vtkIdType>(size_t(c) * nv + t[a]);
      triangles->InsertNextCell(3, ids);
    }
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  grid->SetCells(VTK_TRIANGLE, triangles);
  grid->GetPointData()->AddArray(velocity);
  grid->GetPointData()->AddArray(force);
  grid->GetPointData()->AddArray(cellId);
  grid->GetPointData()->AddArray(idArray);
  writeGrid(grid, path);
}

VtuSeries::VtuSeries(std::string folder, std::string name, std::vector<int> species,
                     std::shared_ptr<const cells::MembranePopulation> membranes)
    : folder_(std::move(folder)), name_(std::move(name)), species_(std::move(species)),
      membranes_(std::move(membranes)) {
  if (name_.empty() || name_.find('/') != std::string::npos)
    fail("vtu: the series name must be a plain file name, got '", name_, "'");
}

void VtuSeries::continueAfter(const std::vector<double>& earlierTimes) {
  if (!times_.empty())
    fail("vtu: a series can go on from earlier frames only before its first write");
  for (size_t k = 0; k < earlierTimes.size(); ++k) {
    if (!std::isfinite(earlierTimes[k]) || (k > 0 && earlierTimes[k] < earlierTimes[k - 1]))
      fail("vtu: the earlier frames' times must be finite and in order, got ", earlierTimes[k],
           " at ", k + 1);
  }
  for (size_t k = 0; k < earlierTimes.size(); ++k) {
    std::ostringstream file;
    file << name_ << '_' << std::setw(6) << std::setfill('0') << k << ".vtu";
    times_.push_back(earlierTimes[k]);
    files_.push_back(file.str());
  }
}

std::string VtuSeries::pvdPath() const { return (std::filesystem::path(folder_) / (name_ + ".pvd")).string(); }

std::string VtuSeries::write(const system::Simulation& sim) {
  std::ostringstream file;
  file << name_ << '_' << std::setw(6) << std::setfill('0') << times_.size()
       << ".vtu";  // as continueAfter names them
  const std::string path = (std::filesystem::path(folder_) / file.str()).string();
  if (membranes_) writeMembranesVtu(path, sim, *membranes_);
  else writeParticlesVtu(path, sim, species_);
  times_.push_back(sim.time());
  files_.push_back(file.str());
  auto collection = [&] {
    AtomicFile pvd(pvdPath());
    auto& out = pvd.stream();
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  "
           "<Collection>\n"
        << std::setprecision(12);
    for (size_t k = 0; k < times_.size(); ++k)
      out << "    <DataSet timestep=\"" << times_[k] << "\" part=\"0\" file=\"" << files_[k]
          << "\"/>\n";
    out << "  </Collection>\n</VTKFile>\n";
    pvd.commit();
  };
  if (sim.domain()) {
    parallel::onRoot(collection);  // (rank 0 writes the collection too)
  } else {
    collection();
  }
  return path;
}

}  // namespace hemo::io
