#pragma once
// Cell models as named parameter sets: the physical properties a model starts from (before a
// script changes any) and the membrane terms it uses. The red cell now; the white cell joins
// with the adhesion experiments.
#include <string>
#include <vector>

#include "core/cells/rbc_model.hpp"

namespace hemo::cells {

struct CellModel {
  const char* name;
  const char* summary;  // what the cell is and where its numbers come from
  RbcProperties properties;
  const char* terms;  // the membrane terms, for add_cells{forces = ...}
};

const std::vector<CellModel>& cellModels();
// The model of that name; an unknown name is an error that lists the known ones.
const CellModel& cellModel(const std::string& name);

}  // namespace hemo::cells
