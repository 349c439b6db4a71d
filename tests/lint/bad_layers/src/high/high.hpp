#pragma once
#include "low/low.hpp"
#include "mid/mid.hpp"
