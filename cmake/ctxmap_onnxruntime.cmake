# ONNX Runtime for the SAM segmenter (docs/segmentation.md). Only its C API header is needed to
# build: the library is loaded at run time (perception/onnx_session.hpp), so a ctxmap built here
# runs without it and says so when a SAM model is configured. Found in ONNXRUNTIME_ROOT (an
# official release archive: include/, lib/) or in .deps/onnxruntime, where scripts/setup unpacks
# the pinned npm package.
set(ONNXRUNTIME_ROOT "$ENV{ONNXRUNTIME_ROOT}" CACHE PATH
    "ONNX Runtime release directory (include/, lib/); empty: .deps/onnxruntime from scripts/setup")
set(_ctxmap_ort_roots ${ONNXRUNTIME_ROOT} ${PROJECT_SOURCE_DIR}/.deps/onnxruntime)
# A cached location whose files went away (.deps removed, another ONNXRUNTIME_ROOT) is searched
# again rather than compiled against.
if(ONNXRUNTIME_INCLUDE_DIR AND NOT EXISTS ${ONNXRUNTIME_INCLUDE_DIR}/onnxruntime_c_api.h)
  unset(ONNXRUNTIME_INCLUDE_DIR CACHE)
endif()
if(ONNXRUNTIME_LIBRARY AND NOT EXISTS ${ONNXRUNTIME_LIBRARY})
  unset(ONNXRUNTIME_LIBRARY CACHE)
endif()
find_path(ONNXRUNTIME_INCLUDE_DIR onnxruntime_c_api.h
          PATHS ${_ctxmap_ort_roots} PATH_SUFFIXES include include/onnxruntime NO_DEFAULT_PATH)
find_library(ONNXRUNTIME_LIBRARY NAMES onnxruntime libonnxruntime.so.1
             PATHS ${_ctxmap_ort_roots} PATH_SUFFIXES lib lib64 NO_DEFAULT_PATH)
if(ONNXRUNTIME_INCLUDE_DIR)
  file(STRINGS ${ONNXRUNTIME_INCLUDE_DIR}/onnxruntime_c_api.h _ctxmap_ort_api
       REGEX "^#define ORT_API_VERSION [0-9]+")
  string(REGEX REPLACE "[^0-9]" "" _ctxmap_ort_api "${_ctxmap_ort_api}")
  if(_ctxmap_ort_api LESS 16)
    message(WARNING "ONNX Runtime headers in ${ONNXRUNTIME_INCLUDE_DIR} declare API ${_ctxmap_ort_api}; "
                    "ctxmap needs 16 or later: the SAM segmenter is left out")
    unset(ONNXRUNTIME_INCLUDE_DIR CACHE)
  endif()
endif()
if(ONNXRUNTIME_INCLUDE_DIR)
  set(CTXMAP_HAVE_ONNXRUNTIME 1)
  message(STATUS "ONNX Runtime: headers ${ONNXRUNTIME_INCLUDE_DIR} (API ${_ctxmap_ort_api}), "
                 "library ${ONNXRUNTIME_LIBRARY}")
else()
  set(CTXMAP_HAVE_ONNXRUNTIME 0)
  message(WARNING "ONNX Runtime not found (run scripts/setup or set ONNXRUNTIME_ROOT): "
                  "ctxmap builds without the SAM segmenter and its tests skip")
endif()

# Only perception/onnx_session.cpp sees the headers and the library's path (baked in as the
# default; an installed ctxmap without that file falls back to the loader's search path, or
# CTXMAP_ONNXRUNTIME_LIBRARY).
function(ctxmap_onnxruntime_sources module)
  set(source ${PROJECT_SOURCE_DIR}/src/ctxmap/${module}/onnx_session.cpp)
  if(CTXMAP_HAVE_ONNXRUNTIME)
    set(defs "CTXMAP_HAVE_ONNXRUNTIME=1")
    if(ONNXRUNTIME_LIBRARY)
      list(APPEND defs "CTXMAP_ONNXRUNTIME_DEFAULT_LIBRARY=\"${ONNXRUNTIME_LIBRARY}\"")
    endif()
    set_source_files_properties(${source} PROPERTIES COMPILE_DEFINITIONS "${defs}"
                                INCLUDE_DIRECTORIES ${ONNXRUNTIME_INCLUDE_DIR})
    target_link_libraries(ctxmap_${module} PRIVATE ${CMAKE_DL_LIBS})
  else()
    set_source_files_properties(${source} PROPERTIES COMPILE_DEFINITIONS "CTXMAP_HAVE_ONNXRUNTIME=0")
  endif()
endfunction()
