# ROS 1 bags are read through Debian's ROS 1 libraries (librosbag-storage-dev, the message
# packages) and transforms are looked up with tf2 (libtf2-dev). Debian's rosbag_storage.pc
# requires a pluginlib.pc that Debian does not ship, so the libraries are found one by one.
find_path(CTXMAP_ROSBAG_INCLUDE_DIR rosbag/bag.h REQUIRED)
find_path(CTXMAP_TF2_INCLUDE_DIR tf2/buffer_core.h REQUIRED)
set(CTXMAP_ROS1_LIBS)
foreach(lib rosbag_storage roscpp_serialization rostime cpp_common console_bridge roslz4 tf2
            boost_filesystem)
  find_library(CTXMAP_ROS1_LIB_${lib} ${lib} REQUIRED)
  list(APPEND CTXMAP_ROS1_LIBS ${CTXMAP_ROS1_LIB_${lib}})
endforeach()
# rosbag/bag.h includes pluginlib, which Debian installs as a ROS 2 package one directory deeper,
# with class_loader and rcpputils beside it.
set(CTXMAP_ROS1_INCLUDE_DIRS /usr/include/pluginlib /usr/include/class_loader
    /usr/include/rcpputils /usr/include/rcutils /usr/include/ament_index_cpp)

# ctxmap_ros1_sources(<module>): the module's files that include ROS 1 headers (ros1_*.cpp and
# transform_tree.cpp) compile as C++17, because the ROS 1 message headers use
# std::allocator<void>::rebind, which C++20 removed.
function(ctxmap_ros1_sources name)
  file(GLOB ros1_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/ctxmap/${name}/ros1_*.cpp
       ${PROJECT_SOURCE_DIR}/src/ctxmap/${name}/transform_tree.cpp)
  set_source_files_properties(${ros1_sources} TARGET_DIRECTORY ctxmap_${name}
                              PROPERTIES COMPILE_OPTIONS "-std=c++17")
  target_include_directories(ctxmap_${name} SYSTEM PRIVATE ${CTXMAP_ROS1_INCLUDE_DIRS})
endfunction()
