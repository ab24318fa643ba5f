#include "core/cells/cell_models.hpp"

#include "core/base/registry.hpp"

namespace hemo::cells {

const std::vector<CellModel>& cellModels() {
  static const std::vector<CellModel> models = {
      {"rbc",
       "healthy red cell of the chapter (section 2.2): mu0 = 6.3 uN/m, k_c = 2.4e-19 J, "
       "eta_m = 0.022 Pa s, A and V of the mesh, T = 310 K",
       RbcProperties{}, "springs,bending,area_volume,viscosity"},
  };
  return models;
}

const CellModel& cellModel(const std::string& name) {
  return registryEntry(cellModels(), name, "cell model", "models");
}

}  // namespace hemo::cells
