#pragma once
// The parameters are part of the public API (include/hedcut/params.h).
#include "hedcut/params.h"
