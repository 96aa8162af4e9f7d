# Warnings and reproducibility flags shared by every dwell target.
# -ffp-contract=off: no fused multiply-add, so results are bit-identical across
# machines and compilers; no -ffast-math, no -march=native in the default build.
add_library(dwell_options INTERFACE)
add_library(dwell::options ALIAS dwell_options)
target_compile_options(dwell_options INTERFACE
  $<BUILD_INTERFACE:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>
  -ffp-contract=off)
if(DWELL_SANITIZE)
  # AddressSanitizer everywhere; UndefinedBehaviorSanitizer on every target but
  # those with the property DWELL_ADDRESS_SANITIZER_ONLY (the tests' own code,
  # tests/CMakeLists.txt): it doubles their compile time and checks test code.
  set(ubsan $<NOT:$<BOOL:$<TARGET_PROPERTY:DWELL_ADDRESS_SANITIZER_ONLY>>>)
  target_compile_options(dwell_options INTERFACE
    $<BUILD_INTERFACE:-fsanitize=address>
    $<BUILD_INTERFACE:$<${ubsan}:-fsanitize=undefined>>
    $<BUILD_INTERFACE:$<${ubsan}:-fno-sanitize-recover=all>>
    $<BUILD_INTERFACE:-fno-omit-frame-pointer>)
  target_link_options(dwell_options INTERFACE
    $<BUILD_INTERFACE:-fsanitize=address,undefined>)
endif()
install(TARGETS dwell_options EXPORT dwellTargets)

# dwell_add_layer(<layer> SOURCES ... DEPENDS ... [PRECOMPILE <header>]): one
# library per layer of DESIGN.md, exported as dwell::<layer>. Its sources reuse
# the precompiled header of src/precompiled/layers.hpp (target dwell_pch), or
# precompile <header> of their own.
function(dwell_add_layer layer)
  cmake_parse_arguments(ARG "" "PRECOMPILE" "SOURCES;DEPENDS" ${ARGN})
  set(target dwell_${layer})
  add_library(${target} ${ARG_SOURCES})
  add_library(dwell::${layer} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${layer} OUTPUT_NAME dwell_${layer}
                                             POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC dwell_options ${ARG_DEPENDS})
  # Build time only: precompiled third-party and standard headers
  # (src/precompiled/); -Winvalid-pch names a source that cannot use them.
  if(ARG_PRECOMPILE)
    target_precompile_headers(${target} PRIVATE ${ARG_PRECOMPILE})
  else()
    target_precompile_headers(${target} REUSE_FROM dwell_pch)
  endif()
  target_compile_options(${target} PRIVATE -Winvalid-pch)
  install(TARGETS ${target} EXPORT dwellTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()
