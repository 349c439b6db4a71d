// side/ is not below mid: an include sideways (finding 4).
#pragma once
#include <vector>

#include "low/low.hpp"
#include "side/side.hpp"
