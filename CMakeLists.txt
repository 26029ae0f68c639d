cmake_minimum_required(VERSION 3.20)

project(phong VERSION 0.1.0 DESCRIPTION "Single-header C99 lighting and rasterization library"
        LANGUAGES C)

# PROJECT_IS_TOP_LEVEL needs CMake 3.21; compute it ourselves.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
    set(PHONG_IS_TOP_LEVEL ON)
else()
    set(PHONG_IS_TOP_LEVEL OFF)
endif()

option(PHONG_BUILD_EXAMPLES "Build the example programs (demo, render, error_vs_time, bench)"
       ${PHONG_IS_TOP_LEVEL})
option(PHONG_BUILD_TESTS "Build the cmocka test suites (needs libcmocka-dev)" OFF)
option(PHONG_WERROR "Treat compiler warnings as errors" OFF)

# Default to Release for single-config generators when no build type is given.
get_property(PHONG_MULTI_CONFIG GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
if(PHONG_IS_TOP_LEVEL AND NOT PHONG_MULTI_CONFIG AND NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
    set_property(CACHE CMAKE_BUILD_TYPE PROPERTY STRINGS Debug Release RelWithDebInfo MinSizeRel)
endif()

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

# Executables land directly in the build directory: build/demo, build/test_lighting, ...
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# ---------------------------------------------------------------------------
# The library: header-only INTERFACE target.
# ---------------------------------------------------------------------------
add_library(phong INTERFACE)
add_library(phong::phong ALIAS phong)
target_include_directories(phong INTERFACE
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(phong INTERFACE c_std_99)
if(UNIX)
    target_link_libraries(phong INTERFACE m)
endif()

# Warning flags for this project's own targets (never pushed onto consumers).
set(PHONG_WARNING_FLAGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
if(PHONG_WERROR)
    list(APPEND PHONG_WARNING_FLAGS -Werror)
endif()
function(phong_set_warnings target)
    foreach(flag IN LISTS PHONG_WARNING_FLAGS)
        target_compile_options(${target} PRIVATE
            $<$<COMPILE_LANG_AND_ID:C,GNU,Clang,AppleClang>:${flag}>
            $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang,AppleClang>:${flag}>)
    endforeach()
endfunction()

# ---------------------------------------------------------------------------
# Install + package config: find_package(phong CONFIG) -> phong::phong
# ---------------------------------------------------------------------------
set(PHONG_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/cmake/phong)

install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/phong.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS phong EXPORT phongTargets)
install(EXPORT phongTargets
    NAMESPACE phong::
    FILE phongTargets.cmake
    DESTINATION ${PHONG_CMAKE_INSTALL_DIR})

file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/phongConfig.cmake.in
"@PACKAGE_INIT@\n\
include(\"\${CMAKE_CURRENT_LIST_DIR}/phongTargets.cmake\")\n\
check_required_components(phong)\n")
configure_package_config_file(
    ${CMAKE_CURRENT_BINARY_DIR}/phongConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/phongConfig.cmake
    INSTALL_DESTINATION ${PHONG_CMAKE_INSTALL_DIR})
write_basic_package_version_file(
    ${CMAKE_CURRENT_BINARY_DIR}/phongConfigVersion.cmake
    VERSION ${PROJECT_VERSION}
    COMPATIBILITY SameMajorVersion
    ARCH_INDEPENDENT)
install(FILES
    ${CMAKE_CURRENT_BINARY_DIR}/phongConfig.cmake
    ${CMAKE_CURRENT_BINARY_DIR}/phongConfigVersion.cmake
    DESTINATION ${PHONG_CMAKE_INSTALL_DIR})

# Also usable straight from a build tree (phong_DIR=<build dir>).
export(EXPORT phongTargets NAMESPACE phong:: FILE ${CMAKE_CURRENT_BINARY_DIR}/phongTargets.cmake)

# ---------------------------------------------------------------------------
# Examples (each is built only if its source exists yet).
# ---------------------------------------------------------------------------
if(PHONG_BUILD_EXAMPLES)
    set(THREADS_PREFER_PTHREAD_FLAG ON)
    find_package(Threads)
    foreach(name demo render error_vs_time bench)
        set(src ${CMAKE_CURRENT_SOURCE_DIR}/examples/${name}.c)
        if(EXISTS ${src})
            add_executable(${name} ${src})
            target_include_directories(${name} PRIVATE
                ${CMAKE_CURRENT_SOURCE_DIR}/examples ${CMAKE_CURRENT_SOURCE_DIR})
            target_link_libraries(${name} PRIVATE phong::phong)
            phong_set_warnings(${name})
            if(name STREQUAL "bench" OR name STREQUAL "error_vs_time")
                if(NOT Threads_FOUND)
                    message(FATAL_ERROR "${name} needs a threads library (find_package(Threads) failed)")
                endif()
                target_link_libraries(${name} PRIVATE Threads::Threads)
            endif()
        endif()
    endforeach()
endif()

# ---------------------------------------------------------------------------
# Tests (cmocka).
# ---------------------------------------------------------------------------
if(PHONG_BUILD_TESTS)
    set(PHONG_CMOCKA_TARGET "")

    find_package(PkgConfig QUIET)
    if(PKG_CONFIG_FOUND)
        pkg_check_modules(CMOCKA IMPORTED_TARGET cmocka)
        if(CMOCKA_FOUND)
            set(PHONG_CMOCKA_TARGET PkgConfig::CMOCKA)
        endif()
    endif()

    if(NOT PHONG_CMOCKA_TARGET)
        find_package(cmocka CONFIG QUIET)
        if(cmocka_FOUND)
            if(TARGET cmocka::cmocka)
                set(PHONG_CMOCKA_TARGET cmocka::cmocka)
            elseif(TARGET cmocka)
                set(PHONG_CMOCKA_TARGET cmocka)
            elseif(CMOCKA_LIBRARIES OR CMOCKA_LIBRARY)
                # Older cmocka configs only set variables; wrap them in a target.
                add_library(phong_cmocka INTERFACE)
                if(CMOCKA_LIBRARIES)
                    target_link_libraries(phong_cmocka INTERFACE ${CMOCKA_LIBRARIES})
                else()
                    target_link_libraries(phong_cmocka INTERFACE ${CMOCKA_LIBRARY})
                endif()
                if(CMOCKA_INCLUDE_DIRS)
                    target_include_directories(phong_cmocka INTERFACE ${CMOCKA_INCLUDE_DIRS})
                elseif(CMOCKA_INCLUDE_DIR)
                    target_include_directories(phong_cmocka INTERFACE ${CMOCKA_INCLUDE_DIR})
                endif()
                set(PHONG_CMOCKA_TARGET phong_cmocka)
            endif()
        endif()
    endif()

    if(NOT PHONG_CMOCKA_TARGET)
        message(FATAL_ERROR
            "cmocka not found: install the Debian package libcmocka-dev (apt-get install libcmocka-dev)")
    endif()
    message(STATUS "phong: using cmocka via ${PHONG_CMOCKA_TARGET}")

    enable_testing()

    function(phong_add_test name)
        add_executable(${name} ${ARGN})
        target_include_directories(${name} PRIVATE
            ${CMAKE_CURRENT_SOURCE_DIR}/tests
            ${CMAKE_CURRENT_SOURCE_DIR}/examples
            ${CMAKE_CURRENT_SOURCE_DIR})
        target_link_libraries(${name} PRIVATE ${PHONG_CMOCKA_TARGET} phong::phong)
        if(UNIX)
            target_link_libraries(${name} PRIVATE m)
        endif()
        target_compile_definitions(${name} PRIVATE PHONG_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
        phong_set_warnings(${name})
        add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
    endfunction()

    file(GLOB PHONG_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.c)
    list(SORT PHONG_TEST_SOURCES)
    foreach(src IN LISTS PHONG_TEST_SOURCES)
        get_filename_component(name ${src} NAME_WE)
        phong_add_test(${name} ${src})
    endforeach()

    # The staged-draw suite runs its jobs on real threads.
    if(TARGET test_jobs)
        set(THREADS_PREFER_PTHREAD_FLAG ON)
        find_package(Threads REQUIRED)
        target_link_libraries(test_jobs PRIVATE Threads::Threads)
    endif()

    # Each PHONG_NO_... option in a translation unit of its own, linked beside the full library.
    file(GLOB PHONG_OPTOUT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/optout/*.c)
    if(TARGET test_optouts)
        target_sources(test_optouts PRIVATE ${PHONG_OPTOUT_SOURCES})
    endif()

    # The two-translation-unit link test: one PHONG_IMPLEMENTATION, two includes.
    set(PHONG_TWO_TU_A ${CMAKE_CURRENT_SOURCE_DIR}/tests/two_tu_a.c)
    set(PHONG_TWO_TU_B ${CMAKE_CURRENT_SOURCE_DIR}/tests/two_tu_b.c)
    if(EXISTS ${PHONG_TWO_TU_A} AND EXISTS ${PHONG_TWO_TU_B})
        phong_add_test(two_tu ${PHONG_TWO_TU_A} ${PHONG_TWO_TU_B})
    endif()

    # The README usage snippet must compile and run: it is cut out of README.md
    # at configure time, so the test and the README cannot drift apart.
    file(READ ${CMAKE_CURRENT_SOURCE_DIR}/README.md PHONG_README)
    string(REGEX MATCH "<!-- readme-example-begin -->[^`]*```c\n(.*)```\n<!-- readme-example-end -->"
           PHONG_README_MATCH "${PHONG_README}")
    if(NOT CMAKE_MATCH_1)
        message(FATAL_ERROR "README.md: the usage example between the readme-example markers is missing")
    endif()
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/readme_example.c "${CMAKE_MATCH_1}")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/README.md)
    phong_add_test(readme_example ${CMAKE_CURRENT_BINARY_DIR}/readme_example.c)

    # The manual's threads example (phong.h, THREADS) is a complete program:
    # cut out of the header comment at configure time, built and run.
    file(READ ${CMAKE_CURRENT_SOURCE_DIR}/phong.h PHONG_HEADER)
    string(REGEX MATCH "// threads-example-begin\n(.*)\n \\*       // threads-example-end"
           PHONG_THREADS_MATCH "${PHONG_HEADER}")
    if(NOT CMAKE_MATCH_1)
        message(FATAL_ERROR "phong.h: the threads example between its markers is missing")
    endif()
    # strip the comment's " *       " from each line
    string(REPLACE "\n *       " "\n" PHONG_THREADS_SRC "\n${CMAKE_MATCH_1}")
    string(REPLACE "\n *\n" "\n\n" PHONG_THREADS_SRC "${PHONG_THREADS_SRC}")
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/threads_example.c "${PHONG_THREADS_SRC}\n")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/phong.h)
    phong_add_test(threads_example ${CMAKE_CURRENT_BINARY_DIR}/threads_example.c)
    set(THREADS_PREFER_PTHREAD_FLAG ON)
    find_package(Threads REQUIRED)
    target_link_libraries(threads_example PRIVATE Threads::Threads)

    # The header must also compile as C++.
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/cxx_compile.cpp)
        enable_language(CXX)
        phong_add_test(cxx_compile ${CMAKE_CURRENT_SOURCE_DIR}/tests/cxx_compile.cpp)
        set_target_properties(cxx_compile PROPERTIES
            CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
    endif()
endif()
