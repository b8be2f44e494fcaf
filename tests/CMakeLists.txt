find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per module, mirroring src/ctxmap/<module>/.
set(CTXMAP_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Real reference data (tests that need it skip when it is absent)")

# The demo hall is recorded once per ctest run and shared by every test that needs a full
# recording (tests run alone, outside ctest, record their own copy).
set(CTXMAP_DEMO_RECORDING "${PROJECT_BINARY_DIR}/test-data/demo_hall")
add_test(NAME record_demo_hall
         COMMAND ctxmap simulate --scene ${PROJECT_SOURCE_DIR}/scenes/demo_hall.yaml
                 --out ${CTXMAP_DEMO_RECORDING} --force)
set_tests_properties(record_demo_hall PROPERTIES FIXTURES_SETUP demo_hall TIMEOUT 300)

function(ctxmap_test_module name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${name} ${sources})
  target_link_libraries(test_${name} PRIVATE ctxmap_pipeline GTest::gtest_main)
  target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(test_${name} PRIVATE
    CTXMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CTXMAP_SHARED_DATA_DIR="${CTXMAP_SHARED_DATA_DIR}"
    CTXMAP_BINARY="$<TARGET_FILE:ctxmap>")
  add_dependencies(test_${name} ctxmap)
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED demo_hall
               ENVIRONMENT "CTXMAP_DEMO_RECORDING=${CTXMAP_DEMO_RECORDING}")
endfunction()

foreach(module core io sim slam eval perception association reasoning fusion viz pipeline apps)
  ctxmap_test_module(${module})
endforeach()

# The reasoning tests run the VLM backends against a cpp-httplib server on loopback. Debian's
# shared library is built with OpenSSL, zlib and Brotli, so the header must see the same macros.
if(NOT HTTPLIB_INCLUDE_DIR OR NOT HTTPLIB_LIBRARY)
  message(FATAL_ERROR "cpp-httplib not found (install libcpp-httplib-dev)")
endif()
# The pipeline tests run the reasoning stage against the same server.
foreach(t test_reasoning test_pipeline)
  if(TARGET ${t})
    target_include_directories(${t} PRIVATE ${HTTPLIB_INCLUDE_DIR})
    target_link_libraries(${t} PRIVATE ${HTTPLIB_LIBRARY})
    target_compile_definitions(${t} PRIVATE CPPHTTPLIB_OPENSSL_SUPPORT
                               CPPHTTPLIB_ZLIB_SUPPORT CPPHTTPLIB_BROTLI_SUPPORT)
  endif()
endforeach()
