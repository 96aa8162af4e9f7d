#pragma once
// The headers every test parses (GoogleTest, Eigen's core, fmt, the standard
// library), precompiled once per preset and reused by each test executable
// (tests/CMakeLists.txt, dwell_add_test): parsed anew they were about 4 s of
// each test file's compile time. Third-party and standard headers only: a
// dwell header here would rebuild every test when it changes.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>
