#pragma once

#include <string>

#include "hitmap/hitmap/HiTMap.h"
#include "hitmap/hitmap/LocalMapper.h"
#include "hitmap/io/ParamTable.h"

namespace hitmap {

// Binds LocalMapper::Params (elevation., traversability., inflation., frontiers.) and HiTMap::Params (the
// mapper's keys at the top level, then roadmap., topology., local_area., loops., correct_on_loop) under prefix.
void bindParams(io::ParamTable& table, const std::string& prefix, LocalMapper::Params& p);
void bindParams(io::ParamTable& table, const std::string& prefix, HiTMap::Params& p);

}  // namespace hitmap
