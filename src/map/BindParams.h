#pragma once

#include <string>

#include "hitmap/io/ParamTable.h"
#include "hitmap/map/Inflation.h"
#include "hitmap/map/LocalElevationMap.h"
#include "hitmap/map/Traversability.h"

namespace hitmap::map {

// Bind every field of a map Params struct under prefix ("elevation" -> "elevation.size_m"); the keys are the
// field names (DESIGN 4). The struct must outlive the table; its constructor still validates the values.
void bindParams(io::ParamTable& table, const std::string& prefix, LocalElevationMap::Params& p);
void bindParams(io::ParamTable& table, const std::string& prefix, Traversability::Params& p);
void bindParams(io::ParamTable& table, const std::string& prefix, Inflation::Params& p);

}  // namespace hitmap::map
