# ctxmap_module(<name> DEPS <targets...>)
# Builds src/ctxmap/<name>/*.cpp into the static library ctxmap_<name>. Sources are globbed with
# CONFIGURE_DEPENDS so adding a file to a module needs no CMake edit.
function(ctxmap_module name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/ctxmap/${name}/*.cpp)
  add_library(ctxmap_${name} STATIC ${sources})
  target_include_directories(ctxmap_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(ctxmap_${name} PUBLIC ${ARG_DEPS})
  target_compile_definitions(ctxmap_${name} PUBLIC CTXMAP_VERSION="${PROJECT_VERSION}")
endfunction()
