#pragma once
#include "mid/mid.hpp"
#include "low/low.hpp"
