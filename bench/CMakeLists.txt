find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ctxmap_pipeline benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE CTXMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endforeach()

# The reasoning benchmark runs the tests' loopback fake VLM server.
target_include_directories(bench_reasoning PRIVATE ${PROJECT_SOURCE_DIR}/tests ${HTTPLIB_INCLUDE_DIR})
target_link_libraries(bench_reasoning PRIVATE ${HTTPLIB_LIBRARY})
target_compile_definitions(bench_reasoning PRIVATE CPPHTTPLIB_OPENSSL_SUPPORT CPPHTTPLIB_ZLIB_SUPPORT
                           CPPHTTPLIB_BROTLI_SUPPORT)

# The parser benchmark replays the io fuzz test's corruptions on its synthetic recording.
find_package(GTest REQUIRED)
target_include_directories(bench_parsers PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(bench_parsers PRIVATE GTest::gtest)

# The bag benchmark writes its bags into the tests' TempDir (removed at exit).
target_include_directories(bench_bag PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

# The SAM benchmark writes the tests' tiny models, records the demo hall as the tests do, and runs
# the ctxmap binary for the pipeline's metrics with a real model.
target_include_directories(bench_sam PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(bench_sam PRIVATE CTXMAP_BINARY="$<TARGET_FILE:ctxmap>")
add_dependencies(bench_sam ctxmap)
