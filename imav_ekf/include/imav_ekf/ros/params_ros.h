// Reads the filter's parameters through the nodelet's ParamReader. Every key is the field's name
// (see README.md); an absent key keeps the default of FilterParams.
#pragma once

#include <string>

#include "imav_common/ros/param_reader.h"
#include "imav_ekf/params.h"

namespace imav::ekf {

// Fills params; returns an empty string or what is wrong beyond the reader's own errors (a list of
// the wrong length, a bad value).
std::string ReadFilterParams(ParamReader* reader, FilterParams* params);

}  // namespace imav::ekf
