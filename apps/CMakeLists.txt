file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ctxmap/*.cpp)
add_executable(ctxmap ${app_sources})
target_link_libraries(ctxmap PRIVATE ctxmap_pipeline CLI11::CLI11)
set_target_properties(ctxmap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
