#pragma once
// The third-party and standard headers nearly every library source parses
// (fmt, Eigen's core, the standard library), precompiled once per preset and
// reused by the layer libraries but dwell_scenario (dwell_add_layer,
// cmake/DwellOptions.cmake).
// Only for build time: no source relies on it, each still includes what it
// uses. Third-party and standard headers only: a dwell header here would
// rebuild every library when it changes. Not for targets whose flags differ
// from the libraries' (-fPIC, the preset's -O level and sanitizers): GCC
// refuses a precompiled header built with other flags.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>
