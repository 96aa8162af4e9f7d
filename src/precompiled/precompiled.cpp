// The object the layer libraries' precompiled header is built with
// (src/precompiled/layers.hpp, src/CMakeLists.txt); it defines nothing.
