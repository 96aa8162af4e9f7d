#pragma once
// The headers of layers.hpp plus what most of the scenario layer's sources
// parse through the simulation's and their own headers (nlohmann/json,
// yaml-cpp, Boost.Random's engine), precompiled for dwell_scenario alone
// (src/scenario/CMakeLists.txt): its flags differ from the other layers' under
// the sanitizers (-O0), and these headers would only slow the layers that do
// not use them. Third-party and standard headers only, as layers.hpp.
#include "layers.hpp"

#include <boost/random/mersenne_twister.hpp>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
