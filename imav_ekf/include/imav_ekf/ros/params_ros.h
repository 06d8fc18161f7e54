// Reads the filter's parameters from a private node handle, once. Every key is the field's name
// (see README.md); an absent key keeps the default of FilterParams.
#pragma once

#include <string>
#include <vector>

#include <ros/node_handle.h>

#include "imav_ekf/params.h"

namespace imav::ekf {

// Fills params; returns an empty string or what is wrong (a list of the wrong shape, a bad value).
// resolved receives one "name = value" line per parameter, for the start-up log.
std::string ReadFilterParams(const ros::NodeHandle& pnh, FilterParams* params, std::vector<std::string>* resolved);

}  // namespace imav::ekf
