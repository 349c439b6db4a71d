#pragma once
#include "low/low.hpp"
// Sideways: side is not below mid (finding 4).
#include <vector>

#include "side/side.hpp"
