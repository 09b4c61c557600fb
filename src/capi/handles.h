// Definitions of the opaque C handles that more than one shim file needs.
#pragma once

#include "core/dataset.h"
#include "grasp/grasp.h"

struct grasp_dataset {
  grasp::Dataset impl;
};
