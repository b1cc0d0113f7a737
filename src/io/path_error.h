#pragma once
// Part of the public API (include/hedcut/errors.h).
#include "hedcut/errors.h"
