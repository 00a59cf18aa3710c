# Build of nonplanar_slicer: the ROS-free core library, the CLI, the tests and the ROS interfaces.
cmake_minimum_required(VERSION 3.16)
project(nonplanar_slicer CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# NPS_ROS=OFF leaves out catkin, the interfaces and the nodes: the sanitizer build needs only the
# core, the tools and the tests, and does not spend its time compiling the ROS parts.
option(NPS_ROS "Build the ROS interfaces and nodes" ON)
# Compile the core, the tools and the gtests with AddressSanitizer and UndefinedBehaviorSanitizer.
option(NPS_SANITIZE "Build with -fsanitize=address,undefined (use clang)" OFF)
# Build the libFuzzer targets of test/fuzz (needs clang).
option(NPS_FUZZ "Build the libFuzzer targets of test/fuzz (clang only)" OFF)
if(NPS_SANITIZE)
  # Every undefined behaviour stops the test that hit it, so ctest cannot pass over one.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g
    -fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/test/sanitize/ignorelist.txt)
  add_link_options(-fsanitize=address,undefined)
endif()
if(NPS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "NPS_FUZZ needs clang (CXX=clang++): libFuzzer is part of clang")
  endif()
  # Coverage feedback from the whole core, not only from the fuzz entry points.
  set(NPS_CORE_FUZZ_FLAGS -fsanitize=fuzzer-no-link
    -fsanitize-coverage-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/test/sanitize/ignorelist.txt)
endif()

# The ROS packages the interfaces and nodes need; catkin_package() passes them on to users.
set(NPS_CATKIN_PACKAGES actionlib actionlib_msgs diagnostic_msgs geometry_msgs roscpp roslib sensor_msgs
  shape_msgs std_msgs std_srvs tf2_ros trajectory_msgs visualization_msgs)
if(NPS_ROS)
  find_package(catkin REQUIRED COMPONENTS message_generation ${NPS_CATKIN_PACKAGES})
else()
  # Where catkin would put the programs, so the tests find them at the same place.
  set(CATKIN_DEVEL_PREFIX ${CMAKE_CURRENT_BINARY_DIR}/devel)
  set(NPS_PROGRAM_DIR ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME})
  set(NPS_BIN_DESTINATION lib/${PROJECT_NAME})
endif()
find_package(Eigen3 REQUIRED)
# TBB ships its own CMake config on Debian 12 (TBBConfig.cmake); catkin_lint knows only the old
# FindTBB of cmake_modules, which this package does not use.
#catkin_lint: ignore_once MISSING_CMAKE_MODULES
find_package(TBB REQUIRED)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(POLYCLIPPING REQUIRED IMPORTED_TARGET polyclipping)
find_package(Threads REQUIRED)
find_package(fcl REQUIRED)
find_package(octomap REQUIRED)
find_package(urdfdom REQUIRED)
# Orocos KDL and kdl_parser serve the arm cell (IK, forward kinematics, Jacobian). kdl_parser's
# header is ROS-free; its CMake config find_package()s urdf, which needs pluginlib (not in
# Debian 12 with this package's dependencies), so the library is found by name.
find_package(orocos_kdl REQUIRED)
#catkin_lint: ignore UNCONFIGURED_BUILD_DEPEND
find_library(NPS_KDL_PARSER_LIBRARY kdl_parser REQUIRED)

if(NPS_ROS)
  add_message_files(DIRECTORY msg FILES SurfaceReport.msg GcodeChunk.msg PrinterStatus.msg SlicePart.msg
    ToolpathSegment.msg Toolpath.msg)
  add_service_files(DIRECTORY srv FILES Slice.srv)
  add_action_files(DIRECTORY action FILES Slice.action)
  generate_messages(DEPENDENCIES std_msgs geometry_msgs shape_msgs actionlib_msgs sensor_msgs)
  catkin_package(CATKIN_DEPENDS message_runtime ${NPS_CATKIN_PACKAGES})
  # Where the programs go (catkin_package() defines the destination): devel/lib/nonplanar_slicer,
  # where rosrun and roslaunch look.
  set(NPS_PROGRAM_DIR ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  set(NPS_BIN_DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

# The core never includes ROS. Debian installs ROS headers in /usr/include, so include paths
# cannot keep them out; this check fails the build instead when a core file names one.
add_custom_target(check_core_has_no_ros
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_layering ${CMAKE_CURRENT_SOURCE_DIR}
  COMMENT "Checking that the core does not include ROS headers")

# The core: one static library per folder, so each stage builds and tests alone.
# Folder and the core folders it depends on:
set(NPS_MODULES geometry io config slicing toolpaths nonplanar collision gcode pipeline driver arm)
set(NPS_DEPS_geometry "")
set(NPS_DEPS_io geometry)
set(NPS_DEPS_config "")
set(NPS_DEPS_slicing geometry)
set(NPS_DEPS_toolpaths geometry slicing config)
set(NPS_DEPS_nonplanar geometry slicing toolpaths config)
set(NPS_DEPS_collision geometry io toolpaths)
set(NPS_DEPS_gcode toolpaths config geometry)
set(NPS_DEPS_pipeline geometry io config slicing toolpaths nonplanar collision gcode)
# The driver (serial port, Marlin host protocol, chunked stream) needs none of the slicer.
set(NPS_DEPS_driver "")
# The arm cell (a serial arm's trajectory from G-code): the reader and the printed volume.
set(NPS_DEPS_arm geometry gcode collision)
foreach(module ${NPS_MODULES})
  file(GLOB MODULE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${module}/*.cpp)
  add_library(nps_${module} STATIC ${MODULE_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/src/common/empty.cpp)
  add_dependencies(nps_${module} check_core_has_no_ros)
  target_include_directories(nps_${module} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_options(nps_${module} PRIVATE -Wall -Wextra ${NPS_CORE_FUZZ_FLAGS})
  target_link_libraries(nps_${module} PUBLIC Eigen3::Eigen PkgConfig::POLYCLIPPING TBB::tbb
    assimp::assimp yaml-cpp Threads::Threads)
  foreach(dep ${NPS_DEPS_${module}})
    target_link_libraries(nps_${module} PUBLIC nps_${dep})
  endforeach()
endforeach()
# FCL (built with OctoMap support on Debian), OctoMap and urdfdom serve the head collision check.
# Their imported targets carry their include directories.
target_link_libraries(nps_collision PUBLIC fcl octomap octomath ${urdfdom_TARGETS})
target_link_libraries(nps_arm PUBLIC ${orocos_kdl_LIBRARIES} ${NPS_KDL_PARSER_LIBRARY} ${urdfdom_TARGETS})
# Where the pipeline finds urdf/ and config/ unless $NPS_SHARE_DIR says otherwise.
target_compile_definitions(nps_pipeline PRIVATE NPS_PACKAGE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_library(nps_core INTERFACE)
target_link_libraries(nps_core INTERFACE nps_pipeline)

add_executable(nps_arm_trajectory tools/nps_arm_trajectory.cpp)
target_link_libraries(nps_arm_trajectory PRIVATE nps_arm)
set_target_properties(nps_arm_trajectory PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${NPS_PROGRAM_DIR})

add_executable(nps_slice tools/nps_slice.cpp)
target_link_libraries(nps_slice PRIVATE nps_core)
set_target_properties(nps_slice PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${NPS_PROGRAM_DIR})

# Meshes the tests (and the model tool) build themselves.
file(GLOB SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/support/*.cpp)
add_library(nps_test_support STATIC ${SUPPORT_SOURCES})
target_include_directories(nps_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/test)
target_link_libraries(nps_test_support PUBLIC nps_io nps_geometry)

add_executable(nps_make_models tools/nps_make_models.cpp)
target_link_libraries(nps_make_models PRIVATE nps_test_support)
set_target_properties(nps_make_models PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${NPS_PROGRAM_DIR})

# The independent checker (test/checker, namespace nps::check): G-code replay against the head's
# cone and its URDF links (read with urdfdom, meshes with assimp), top error, kept and brute-force reachable nonplanar area. It shares no code with
# nonplanar/, collision/ or gcode/, so it cannot agree with them on a mistake.
file(GLOB CHECK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/checker/*.cpp)
add_library(nps_check STATIC ${CHECK_SOURCES})
target_include_directories(nps_check PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/test)
target_compile_options(nps_check PRIVATE -Wall -Wextra)
target_link_libraries(nps_check PUBLIC nps_geometry nps_config TBB::tbb ${urdfdom_TARGETS} assimp::assimp)
# Where options_from finds printhead_urdf unless $NPS_SHARE_DIR says otherwise (as the slicer does).
target_compile_definitions(nps_check PRIVATE NPS_CHECK_PACKAGE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
# nps_check judge MODEL GCODE ... and nps_check parts OUT_DIR (the generated parts as STL).
add_executable(nps_check_tool test/checker/tool/nps_check.cpp)
set_target_properties(nps_check_tool PROPERTIES OUTPUT_NAME nps_check RUNTIME_OUTPUT_DIRECTORY ${NPS_PROGRAM_DIR})
target_link_libraries(nps_check_tool PRIVATE nps_check nps_test_support nps_core)

# A virtual Marlin printer on a pseudo-terminal, for the driver's tests, benchmark and demo. It
# shares no code with the driver, so the two cannot agree on a mistake.
# The printer model (nps_marlin_model) is a library so the driver's gtests drive the same model
# in simulated time that the program runs on a pty: one printer model, not two.
file(GLOB VIRTUAL_PRINTER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/virtual_printer/*.cpp)
add_library(nps_marlin_model STATIC ${VIRTUAL_PRINTER_SOURCES})
target_include_directories(nps_marlin_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tools)
target_compile_options(nps_marlin_model PRIVATE -Wall -Wextra)
target_link_libraries(nps_marlin_model PUBLIC util)
add_executable(nps_virtual_printer tools/nps_virtual_printer.cpp)
target_compile_options(nps_virtual_printer PRIVATE -Wall -Wextra)
target_link_libraries(nps_virtual_printer PRIVATE nps_marlin_model Threads::Threads)
set_target_properties(nps_virtual_printer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${NPS_PROGRAM_DIR})

# One gtest executable per core folder: test/<folder>/*.cpp -> test_<folder>.
if(CATKIN_ENABLE_TESTING OR NOT DEFINED CATKIN_ENABLE_TESTING)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  foreach(folder geometry io slicing toolpaths nonplanar collision gcode config pipeline driver arm)
    file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/${folder}/*.cpp)
    if(TEST_SOURCES)
      add_executable(test_${folder} ${TEST_SOURCES})
      list(APPEND NPS_TEST_TARGETS test_${folder})
      # nps_sliced_part: every test that slices writes its G-code through the checker's print-order test.
      target_link_libraries(test_${folder} PRIVATE nps_${folder} nps_core nps_test_support nps_sliced_part GTest::gtest_main)
      target_compile_definitions(test_${folder} PRIVATE
        NPS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" NPS_CLI="$<TARGET_FILE:nps_slice>"
        NPS_VIRTUAL_PRINTER="$<TARGET_FILE:nps_virtual_printer>")
      if(folder STREQUAL "pipeline" OR folder STREQUAL "arm")
        add_dependencies(test_${folder} nps_slice)
      endif()
      if(folder STREQUAL "arm")
        add_dependencies(test_${folder} nps_arm_trajectory)
        target_compile_definitions(test_${folder} PRIVATE NPS_ARM_CLI="$<TARGET_FILE:nps_arm_trajectory>")
      endif()
      if(folder STREQUAL "driver")
        add_dependencies(test_${folder} nps_virtual_printer)
        target_link_libraries(test_${folder} PRIVATE nps_marlin_model util)
      endif()
      if(folder STREQUAL "arm")
        # The arm's jobs share one slicing of each model within a process: one process for them
        # (ArmJobs, which the sanitizer build leaves out as slow) and one for the rest.
        add_test(NAME ArmJobs COMMAND test_arm --gtest_filter=SlicedModels/* WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
        add_test(NAME ArmCell COMMAND test_arm --gtest_filter=-SlicedModels/* WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
        set_tests_properties(ArmJobs ArmCell PROPERTIES TIMEOUT 900)
      else()
        gtest_discover_tests(test_${folder} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
          DISCOVERY_TIMEOUT 60)
      endif()
    endif()
  endforeach()
endif()

# The checker's own tests and the replay of the thesis models (test/reachability/*_test.cpp but the
# property tests) run in ctest. test_reachability holds the property tests on the generated parts,
# which judge the slicer's clearance against the brute force (issue 11); they join ctest (label
# 'reachability') unless -DNPS_REACHABILITY_CTEST=OFF.
option(NPS_REACHABILITY_CTEST "Run the reachability property tests (test_reachability) in ctest" ON)
option(NPS_CORPUS_CTEST "Run the combination matrix's sample on the real models (bench/corpus --sample) in ctest" ON)
if(CATKIN_ENABLE_TESTING OR NOT DEFINED CATKIN_ENABLE_TESTING)
  add_library(nps_sliced_part STATIC ${CMAKE_CURRENT_SOURCE_DIR}/test/reachability/sliced_part.cpp)
  target_include_directories(nps_sliced_part PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/test)
  target_link_libraries(nps_sliced_part PUBLIC nps_check nps_core nps_test_support GTest::gtest)
  add_executable(test_checker ${CMAKE_CURRENT_SOURCE_DIR}/test/reachability/checker_can_fail_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test/reachability/checker_head_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test/reachability/generated_parts_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test/reachability/thesis_models_replay_test.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/test/reachability/surface_finish_test.cpp)
  target_link_libraries(test_checker PRIVATE nps_sliced_part GTest::gtest_main)
  list(APPEND NPS_TEST_TARGETS test_checker)
  gtest_discover_tests(test_checker WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)
  # Support, bridges and overhangs (issue 12), judged by the checker's bead replay.
  file(GLOB SUPPORT_MATERIAL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/support_material/*_test.cpp)
  add_executable(test_support_material ${SUPPORT_MATERIAL_TESTS})
  target_link_libraries(test_support_material PRIVATE nps_sliced_part GTest::gtest_main)
  list(APPEND NPS_TEST_TARGETS test_support_material)
  gtest_discover_tests(test_support_material WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)
  add_executable(test_reachability ${CMAKE_CURRENT_SOURCE_DIR}/test/reachability/reachability_property_test.cpp)
  target_link_libraries(test_reachability PRIVATE nps_sliced_part TBB::tbb GTest::gtest_main)
  list(APPEND NPS_TEST_TARGETS test_reachability)
  if(NPS_CORPUS_CTEST)
  # The combination matrix's fixed sample on real models (issue 22): the corpus is prepared from
  # Debian's packages by scripts/fetch_real_models (a fixture, cached in the build tree), every
  # cell is sliced by nps_slice, replayed by nps_check and set against PrusaSlicer (bench/corpus).
  add_test(NAME RealModelsFetch COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/fetch_real_models
    ${CMAKE_CURRENT_BINARY_DIR}/real_models)
  set_tests_properties(RealModelsFetch PROPERTIES FIXTURES_SETUP real_models TIMEOUT 1200 LABELS corpus)
  add_test(NAME CorpusMatrixSample COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench/corpus --sample
    --models ${CMAKE_CURRENT_BINARY_DIR}/real_models ${NPS_PROGRAM_DIR})
  set_tests_properties(CorpusMatrixSample PROPERTIES FIXTURES_REQUIRED real_models TIMEOUT 1200 LABELS corpus)
  endif()
  if(NPS_REACHABILITY_CTEST)
    # One process per head: its tests share one slicing of the 55 parts (a cache per process),
    # which a process per test (gtest_discover_tests) would repeat for each.
    foreach(head NozzleOnlyCone DefaultHead)
      add_test(NAME Reachability${head} COMMAND test_reachability --gtest_filter=Reachability${head}.*
        WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
      set_tests_properties(Reachability${head} PROPERTIES LABELS reachability TIMEOUT 1800)
    endforeach()
  endif()
endif()

# libFuzzer targets: test/fuzz/<name>_fuzz.cpp -> fuzz_<name>, run by scripts/test_sanitizers
# and bench/fuzz on the seeds of test/fuzz/corpus/<name>/.
if(NPS_FUZZ)
  file(GLOB FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/fuzz/*_fuzz.cpp)
  foreach(fuzz_source ${FUZZ_SOURCES})
    get_filename_component(fuzz_name ${fuzz_source} NAME_WE)
    string(REGEX REPLACE "_fuzz$" "" fuzz_name ${fuzz_name})
    add_executable(fuzz_${fuzz_name} ${fuzz_source})
    list(APPEND NPS_FUZZ_TARGETS fuzz_${fuzz_name})
    target_compile_options(fuzz_${fuzz_name} PRIVATE -Wall -Wextra)
    target_link_options(fuzz_${fuzz_name} PRIVATE -fsanitize=fuzzer)
    target_include_directories(fuzz_${fuzz_name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test)
    target_link_libraries(fuzz_${fuzz_name} PRIVATE nps_core nps_driver)
    set_target_properties(fuzz_${fuzz_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fuzz)
  endforeach()
endif()
# The gtests and the fuzz targets as one goal, so make builds them in parallel: the sanitizer
# build needs nothing else.
add_custom_target(nps_tests_and_fuzzers DEPENDS ${NPS_TEST_TARGETS} ${NPS_FUZZ_TARGETS})

install(TARGETS nps_slice nps_arm_trajectory nps_make_models nps_virtual_printer nps_check_tool RUNTIME DESTINATION ${NPS_BIN_DESTINATION})

if(NPS_ROS)
# What the nodes and launch files read at run time: from the install space they find it there
# (ros::package::getPath), never in the source tree.
install(DIRECTORY config urdf launch models rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# demo.launch starts it.
install(PROGRAMS scripts/slice_once scripts/arm_follower DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# scripts/setup, demo, demo_cli, test, test_sanitizers, check_layering and bench/ are the
# developer's commands of a source checkout (they build, test and measure the tree they are in),
# not programs of the installed package.
#catkin_lint: ignore UNINSTALLED_SCRIPT

# --- ROS node ---
# slicer_node: the /slice service and the /slice_action action. Only src/ros/ and
# include/nonplanar_slicer/ros/ see ROS.
# Directory-wide, so only the targets defined from here on (the ROS ones) see the ROS headers.
include_directories(${catkin_INCLUDE_DIRS})
file(GLOB NPS_ROS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/ros/*.cpp)
list(FILTER NPS_ROS_SOURCES EXCLUDE REGEX ".*_main\\.cpp$")
add_library(nps_ros STATIC ${NPS_ROS_SOURCES})
add_dependencies(nps_ros ${PROJECT_NAME}_generate_messages_cpp)
target_compile_options(nps_ros PRIVATE -Wall -Wextra)
target_link_libraries(nps_ros PUBLIC nps_core nps_arm ${catkin_LIBRARIES} Threads::Threads)

add_executable(slicer_node src/ros/slicer_node_main.cpp)
target_link_libraries(slicer_node PRIVATE nps_ros)
set_target_properties(slicer_node PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${NPS_PROGRAM_DIR})
install(TARGETS slicer_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# printer_driver_node: /printer/gcode -> Marlin host protocol -> serial port; stream_gcode: streams a
# file to it. The driver module (nps_driver) needs none of the slicer.
target_link_libraries(nps_ros PUBLIC nps_driver)
add_executable(printer_driver_node src/ros/printer_driver_main.cpp)
add_executable(stream_gcode src/ros/stream_gcode_main.cpp)
foreach(driver_program printer_driver_node stream_gcode)
  target_link_libraries(${driver_program} PRIVATE nps_ros nps_driver)
  set_target_properties(${driver_program} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${NPS_PROGRAM_DIR})
endforeach()
install(TARGETS printer_driver_node stream_gcode RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# toolpath_to_trajectory: the example cell bridge, ~toolpath -> trajectory_msgs/JointTrajectory.
add_executable(toolpath_to_trajectory src/ros/toolpath_to_trajectory_main.cpp)
target_link_libraries(toolpath_to_trajectory PRIVATE nps_ros)
set_target_properties(toolpath_to_trajectory PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${NPS_PROGRAM_DIR})
install(TARGETS toolpath_to_trajectory RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# arm_trajectory: the arm cell bridge, ~toolpath -> the arm's and the extruder's JointTrajectory.
add_executable(arm_trajectory src/ros/arm_trajectory_main.cpp)
target_link_libraries(arm_trajectory PRIVATE nps_ros)
set_target_properties(arm_trajectory PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${NPS_PROGRAM_DIR})
install(TARGETS arm_trajectory RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# What the rostests start.
set(NPS_ROS_PROGRAMS slicer_node printer_driver_node stream_gcode toolpath_to_trajectory arm_trajectory nps_slice
  nps_virtual_printer)
# The rostests (test/ros/*.test: the node's, the driver's, the toolpath's, the bad-input corpus
# and the load test): `catkin_make run_tests` in a workspace runs them; scripts/test calls rostest
# on each, after ctest.
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB NPS_ROSTESTS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/*.test)
  foreach(rostest_file ${NPS_ROSTESTS})
    add_rostest(${rostest_file} DEPENDENCIES ${NPS_ROS_PROGRAMS})
  endforeach()
endif()
# --- end ROS node ---
endif()
