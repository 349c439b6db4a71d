// Up the order (finding 3), and so a cycle of the includes, low -> high -> low (finding 5).
#pragma once
#include "high/high.hpp"
