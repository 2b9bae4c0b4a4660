#pragma once

#include <string>

#include "hitmap/io/ParamTable.h"
#include "hitmap/roadmap/Roadmap.h"

namespace hitmap::roadmap {

// Binds every field of Roadmap::Params under prefix; keys are the field names (DESIGN 4).
void bindParams(io::ParamTable& table, const std::string& prefix, Roadmap::Params& p);

}  // namespace hitmap::roadmap
