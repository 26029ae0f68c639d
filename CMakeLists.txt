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
option(PHONG_INSTALL "Install phong.h, the CMake package files and phong.pc" ${PHONG_IS_TOP_LEVEL})

# The header's version macros must say what project() says.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/phong.h PHONG_VERSION_LINES
     REGEX "^#define PHONG_VERSION_(MAJOR|MINOR|PATCH) [0-9]+$")
string(REGEX REPLACE "[^\n;]*_MAJOR ([0-9]+);[^\n;]*_MINOR ([0-9]+);[^\n;]*_PATCH ([0-9]+)" "\\1.\\2.\\3"
       PHONG_HEADER_VERSION "${PHONG_VERSION_LINES}")
if(NOT PHONG_HEADER_VERSION STREQUAL PROJECT_VERSION)
    message(FATAL_ERROR "phong.h says version ${PHONG_HEADER_VERSION}, project() says ${PROJECT_VERSION}")
endif()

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
# Install + package config: find_package(phong CONFIG) -> phong::phong, and
# pkg-config: cc prog.c $(pkg-config --cflags --libs phong). PHONG_INSTALL
# (on by default only at top level) guards every install rule, so a project
# that add_subdirectory()s phong installs nothing of it unless it asks.
# ---------------------------------------------------------------------------
set(PHONG_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/cmake/phong)
set(PHONG_PKGCONFIG_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/pkgconfig)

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

# phong.pc finds its prefix from where it lies (${pcfiledir}), so it stays
# right under `cmake --install --prefix DIR`; absolute install dirs are used as given.
if(IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}" OR IS_ABSOLUTE "${PHONG_PKGCONFIG_INSTALL_DIR}")
    set(PHONG_PC_INCLUDEDIR "${CMAKE_INSTALL_FULL_INCLUDEDIR}")
else()
    file(RELATIVE_PATH PHONG_PC_UP "/p/${PHONG_PKGCONFIG_INSTALL_DIR}" "/p")
    string(REGEX REPLACE "/$" "" PHONG_PC_UP "${PHONG_PC_UP}")
    set(PHONG_PC_INCLUDEDIR "\${pcfiledir}/${PHONG_PC_UP}/${CMAKE_INSTALL_INCLUDEDIR}")
endif()
set(PHONG_PC_LIBS "")
if(UNIX)
    set(PHONG_PC_LIBS "-lm")
endif()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/phong.pc
"includedir=${PHONG_PC_INCLUDEDIR}\n\
\n\
Name: phong\n\
Description: ${PROJECT_DESCRIPTION}\n\
Version: ${PROJECT_VERSION}\n\
Cflags: -I\${includedir}\n\
Libs: ${PHONG_PC_LIBS}\n")

# phong is in an installed export set even without PHONG_INSTALL: a project
# that add_subdirectory()s phong and install(EXPORT)s a library of its own
# linking phong::phong fails to generate otherwise ("requires target phong
# that is not in any export set"). Without PHONG_INSTALL the set is in a
# component of its own, left out of a plain install, so nothing is installed.
install(TARGETS phong EXPORT phongTargets)
if(PHONG_INSTALL)
    set(PHONG_EXPORT_WHERE "")
else()
    set(PHONG_EXPORT_WHERE COMPONENT phong_export EXCLUDE_FROM_ALL)
endif()
install(EXPORT phongTargets
    NAMESPACE phong::
    FILE phongTargets.cmake
    DESTINATION ${PHONG_CMAKE_INSTALL_DIR}
    ${PHONG_EXPORT_WHERE})
if(PHONG_INSTALL)
    install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/phong.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
    install(FILES
        ${CMAKE_CURRENT_BINARY_DIR}/phongConfig.cmake
        ${CMAKE_CURRENT_BINARY_DIR}/phongConfigVersion.cmake
        DESTINATION ${PHONG_CMAKE_INSTALL_DIR})
    install(FILES ${CMAKE_CURRENT_BINARY_DIR}/phong.pc DESTINATION ${PHONG_PKGCONFIG_INSTALL_DIR})
endif()

# Also usable straight from a build tree (phong_DIR=<build dir>).
export(TARGETS phong NAMESPACE phong:: FILE ${CMAKE_CURRENT_BINARY_DIR}/phongTargets.cmake)

# ---------------------------------------------------------------------------
# The implementation in its default configuration, compiled once
# (examples/phong_impl.c) and linked by the examples and by every test suite
# that needs no configuration of its own. A static library: a program that
# compiles its own implementation defines every symbol itself and pulls
# nothing from it.
# ---------------------------------------------------------------------------
if(PHONG_BUILD_EXAMPLES OR PHONG_BUILD_TESTS)
    add_library(phong_impl STATIC ${CMAKE_CURRENT_SOURCE_DIR}/examples/phong_impl.c)
    target_link_libraries(phong_impl PUBLIC phong::phong)
    phong_set_warnings(phong_impl)
endif()

# ---------------------------------------------------------------------------
# Examples (each is built only if its source exists yet).
# ---------------------------------------------------------------------------
if(PHONG_BUILD_EXAMPLES)
    set(THREADS_PREFER_PTHREAD_FLAG ON)
    find_package(Threads)
    foreach(name demo render error_vs_time bench cornell)
        set(src ${CMAKE_CURRENT_SOURCE_DIR}/examples/${name}.c)
        if(EXISTS ${src})
            add_executable(${name} ${src})
            target_include_directories(${name} PRIVATE
                ${CMAKE_CURRENT_SOURCE_DIR}/examples ${CMAKE_CURRENT_SOURCE_DIR})
            target_link_libraries(${name} PRIVATE phong_impl)
            phong_set_warnings(${name})
            if(name STREQUAL "cornell") # the shipped model, wherever it is run
                target_compile_definitions(cornell PRIVATE
                    PHONG_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
            endif()
            if(name STREQUAL "bench" OR name STREQUAL "error_vs_time" OR name STREQUAL "render")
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
        if(NOT PHONG_WERROR)
            phong_test_opt(${name} -O0)
        endif()
        add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
    endfunction()

    # Test programs check behaviour, not speed: the optimised build of the
    # implementation is phong_impl's, which most suites link, and the suites
    # that compile the implementation in a configuration of their own check
    # that it compiles, links and gives the same pixels. So in an optimised
    # build the test programs compile at -O0 (about a ninth of the -O3 time),
    # except with PHONG_WERROR, the warning builds: there they keep the build
    # type's level and those own-configuration suites take -O1 (marked by
    # phong_quick_build), which keeps the flow-based warnings at a third of
    # the -O3 time.
    function(phong_test_opt target level)
        foreach(lang C CXX)
            target_compile_options(${target} PRIVATE
                "$<$<AND:$<CONFIG:Release,RelWithDebInfo,MinSizeRel>,$<COMPILE_LANG_AND_ID:${lang},GNU,Clang,AppleClang>>:${level}>")
        endforeach()
    endfunction()
    function(phong_quick_build target)
        if(PHONG_WERROR)
            phong_test_opt(${target} -O1)
        endif()
    endfunction()

    file(GLOB PHONG_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.c)
    list(SORT PHONG_TEST_SOURCES)
    foreach(src IN LISTS PHONG_TEST_SOURCES)
        get_filename_component(name ${src} NAME_WE)
        phong_add_test(${name} ${src})
        target_link_libraries(${name} PRIVATE phong_impl)
    endforeach()

    # The staged-draw suite runs its jobs on real threads, and compiles the
    # implementation itself (with an allocation counter), so quickly.
    if(TARGET test_jobs)
        phong_quick_build(test_jobs)
        set(THREADS_PREFER_PTHREAD_FLAG ON)
        find_package(Threads REQUIRED)
        target_link_libraries(test_jobs PRIVATE Threads::Threads)
    endif()

    # Copies of the library in configurations of their own, linked beside the
    # full one: made static by a user's own PHONGDEF, and each PHONG_NO_...
    # option in a translation unit of its own.
    file(GLOB PHONG_OPTOUT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/optout/*.c)
    if(TARGET test_usage)
        target_sources(test_usage PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests/phongdef_static.c
                                          ${PHONG_OPTOUT_SOURCES})
        phong_quick_build(test_usage)
    endif()

    # Private copies of the library beside the full one: the plain-C kernels'
    # bits, and the pixel-by-pixel resolve's, against the vector paths'.
    if(TARGET test_isa)
        target_sources(test_isa PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests/isa_plain.c
                                        ${CMAKE_CURRENT_SOURCE_DIR}/tests/isa_scalar_resolve.c)
    endif()

    # The two-translation-unit link test: one PHONG_IMPLEMENTATION, two includes.
    set(PHONG_TWO_TU_A ${CMAKE_CURRENT_SOURCE_DIR}/tests/two_tu_a.c)
    set(PHONG_TWO_TU_B ${CMAKE_CURRENT_SOURCE_DIR}/tests/two_tu_b.c)
    if(EXISTS ${PHONG_TWO_TU_A} AND EXISTS ${PHONG_TWO_TU_B})
        phong_add_test(two_tu ${PHONG_TWO_TU_A} ${PHONG_TWO_TU_B})
        phong_quick_build(two_tu)
    endif()

    # The README usage snippet must compile and run, as C99 and as C++, with no
    # warning under the flags the README names: it is cut out of README.md at
    # configure time, so the test and the README cannot drift apart.
    file(READ ${CMAKE_CURRENT_SOURCE_DIR}/README.md PHONG_README)
    string(REGEX MATCH "<!-- readme-example-begin -->[^`]*```c\n(.*)```\n<!-- readme-example-end -->"
           PHONG_README_MATCH "${PHONG_README}")
    if(NOT CMAKE_MATCH_1)
        message(FATAL_ERROR "README.md: the usage example between the readme-example markers is missing")
    endif()
    set(PHONG_README_EXAMPLE "${CMAKE_MATCH_1}")
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/readme_example.c "${PHONG_README_EXAMPLE}")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/README.md)
    # The example programs write their pictures into test_runs/NAME, made
    # before and removed after the tests that need it (a fixture), so the
    # test run leaves no file in the build directory.
    set(PHONG_RUNS ${CMAKE_BINARY_DIR}/test_runs)
    add_test(NAME test_runs_setup
        COMMAND ${CMAKE_COMMAND} -E make_directory ${PHONG_RUNS}/readme_example
                ${PHONG_RUNS}/readme_example_cxx ${PHONG_RUNS}/manual_example
                ${PHONG_RUNS}/manual_first_program
                ${PHONG_RUNS}/threads_example ${PHONG_RUNS}/cornell)
    add_test(NAME test_runs_cleanup COMMAND ${CMAKE_COMMAND} -E rm -rf ${PHONG_RUNS})
    set_tests_properties(test_runs_setup PROPERTIES FIXTURES_SETUP phong_runs)
    set_tests_properties(test_runs_cleanup PROPERTIES FIXTURES_CLEANUP phong_runs)
    # A locale whose decimal point is ',' for test_parsers (the parsers must
    # read '.' whatever the locale), made where localedef can make one;
    # the test is skipped where none exists.
    find_program(PHONG_LOCALEDEF localedef)
    if(PHONG_LOCALEDEF)
        add_test(NAME locale_setup
            COMMAND sh -c "mkdir -p '${PHONG_RUNS}/locales' && '${PHONG_LOCALEDEF}' -i de_DE -f UTF-8 '${PHONG_RUNS}/locales/de_DE.UTF-8' >/dev/null 2>&1; '${PHONG_LOCALEDEF}' -i ps_AF -f UTF-8 '${PHONG_RUNS}/locales/ps_AF.UTF-8' >/dev/null 2>&1 || true")
        set_tests_properties(locale_setup PROPERTIES FIXTURES_SETUP phong_locale
                             FIXTURES_REQUIRED phong_runs)
        set_tests_properties(test_parsers PROPERTIES FIXTURES_REQUIRED phong_locale
                             ENVIRONMENT "LOCPATH=${PHONG_RUNS}/locales")
    endif()
    function(phong_run_in_own_dir name)
        set_tests_properties(${name} PROPERTIES WORKING_DIRECTORY ${PHONG_RUNS}/${name}
                             FIXTURES_REQUIRED phong_runs)
    endfunction()

    phong_add_test(readme_example ${CMAKE_CURRENT_BINARY_DIR}/readme_example.c)
    phong_run_in_own_dir(readme_example)
    target_compile_options(readme_example PRIVATE
        $<$<C_COMPILER_ID:GNU,Clang,AppleClang>:-Wall -Wextra -Wpedantic -Werror>)
    phong_quick_build(readme_example)

    enable_language(CXX)
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp "${PHONG_README_EXAMPLE}")
    phong_add_test(readme_example_cxx ${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp)
    target_compile_options(readme_example_cxx PRIVATE
        $<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-Wall -Wextra -Werror>)
    phong_quick_build(readme_example_cxx)
    phong_run_in_own_dir(readme_example_cxx) # both programs write sphere.png

    # The manual's examples are complete programs: each is cut out of the
    # header comment at configure time (REGEX's first group, the comment's
    # " *       " margin taken off), built and run as test NAME.
    file(READ ${CMAKE_CURRENT_SOURCE_DIR}/phong.h PHONG_HEADER)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/phong.h)
    function(phong_header_example name regex what)
        string(REGEX MATCH "${regex}" match "${PHONG_HEADER}")
        if(NOT CMAKE_MATCH_1)
            message(FATAL_ERROR "phong.h: ${what} is missing")
        endif()
        string(REPLACE "\n *       " "\n" src "\n${CMAKE_MATCH_1}")
        string(REPLACE "\n *\n" "\n\n" src "${src}")
        file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/${name}.c "${src}\n")
        phong_add_test(${name} ${CMAKE_CURRENT_BINARY_DIR}/${name}.c)
        phong_run_in_own_dir(${name})
    endfunction()

    # USAGE's shortest complete program (it defines PHONG_IMPLEMENTATION itself)
    phong_header_example(manual_first_program
        "The shortest complete program[^\n]*\n[^\n]*\n \\*\n(( \\*       [^\n]*\n| \\*\n)+)"
        "the USAGE section's shortest complete program")
    target_compile_options(manual_first_program PRIVATE
        $<$<C_COMPILER_ID:GNU,Clang,AppleClang>:-Wall -Wextra -Wpedantic -Werror>)
    phong_quick_build(manual_first_program)
    # USAGE's whole scene
    phong_header_example(manual_example
        "A whole scene[^\n]*\n[^\n]*\n[^\n]*\n \\*\n(( \\*       [^\n]*\n| \\*\n)+)"
        "the USAGE section's whole-scene example")
    target_link_libraries(manual_example PRIVATE phong_impl)
    # THREADS' frame of two objects on four threads
    phong_header_example(threads_example
        "// threads-example-begin\n(.*)\n \\*       // threads-example-end"
        "the threads example between its markers")
    phong_quick_build(threads_example)
    set(THREADS_PREFER_PTHREAD_FLAG ON)
    find_package(Threads REQUIRED)
    target_link_libraries(threads_example PRIVATE Threads::Threads)

    # The Cornell box from its own MTL (examples/cornell.c): draws and writes cornell.png.
    if(PHONG_BUILD_EXAMPLES AND TARGET cornell)
        add_test(NAME cornell COMMAND cornell)
        phong_run_in_own_dir(cornell)
    endif()

    # The example programs' command lines and the PNG files they write.
    if(PHONG_BUILD_EXAMPLES AND TARGET render AND TARGET demo AND TARGET bench
       AND TARGET error_vs_time)
        phong_add_test(cli_test ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_test.c)
        target_link_libraries(cli_test PRIVATE phong_impl)
        target_compile_definitions(cli_test PRIVATE PHONG_BIN_DIR="${CMAKE_BINARY_DIR}")
        add_dependencies(cli_test render demo bench error_vs_time)
    endif()

    # Install into a fresh prefix and build the README example with pkg-config's flags.
    if(PHONG_INSTALL AND PKG_CONFIG_FOUND)
        add_test(NAME install_pkgconfig
            COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DCONFIG=$<CONFIG>
                    -DCC=${CMAKE_C_COMPILER} -DPKG_CONFIG=${PKG_CONFIG_EXECUTABLE}
                    -DSOURCE=${CMAKE_CURRENT_BINARY_DIR}/readme_example.c
                    -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/install_pkgconfig.cmake)
    endif()

    # A project that add_subdirectory()s phong can export a library of its own
    # that links it (see the install rules above).
    add_test(NAME subdirectory_export
        COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
                -DWORK_DIR=${CMAKE_BINARY_DIR}/subdirectory_export -DCC=${CMAKE_C_COMPILER}
                -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/subdirectory_export.cmake)

    # The same bits whatever the flags the implementation is built with:
    # tests/build_bits.c at -O2 as the project builds it, in GCC's GNU mode
    # with -march=native and with -mfma (where GCC fuses a*b+c by default),
    # and as C++; the test compares what they print.
    if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
        include(CheckCCompilerFlag)
        set(PHONG_BITS "")
        function(phong_build_bits name src)
            add_executable(${name} ${src})
            target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                                       ${CMAKE_CURRENT_SOURCE_DIR}/tests)
            target_compile_options(${name} PRIVATE -O2 ${ARGN})
            if(UNIX)
                target_link_libraries(${name} PRIVATE m)
            endif()
            set(PHONG_BITS "${PHONG_BITS}|$<TARGET_FILE:${name}>" PARENT_SCOPE)
        endfunction()
        phong_build_bits(build_bits ${CMAKE_CURRENT_SOURCE_DIR}/tests/build_bits.c)
        check_c_compiler_flag(-march=native PHONG_HAVE_MARCH_NATIVE)
        check_c_compiler_flag(-mfma PHONG_HAVE_MFMA)
        if(PHONG_HAVE_MARCH_NATIVE)
            phong_build_bits(build_bits_native ${CMAKE_CURRENT_SOURCE_DIR}/tests/build_bits.c
                             -march=native)
            set_target_properties(build_bits_native PROPERTIES C_EXTENSIONS ON)
            phong_build_bits(build_bits_cxx ${CMAKE_CURRENT_SOURCE_DIR}/tests/build_bits_cxx.cpp
                             -march=native)
        endif()
        if(PHONG_HAVE_MFMA)
            phong_build_bits(build_bits_fma ${CMAKE_CURRENT_SOURCE_DIR}/tests/build_bits.c -mfma)
            set_target_properties(build_bits_fma PROPERTIES C_EXTENSIONS ON)
        endif()
        string(SUBSTRING "${PHONG_BITS}" 1 -1 PHONG_BITS)
        add_test(NAME build_bits
            COMMAND ${CMAKE_COMMAND} "-DPROGRAMS=${PHONG_BITS}"
                    -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/build_bits.cmake)
    endif()

    # The header must also compile as C++.
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/cxx_compile.cpp)
        phong_add_test(cxx_compile ${CMAKE_CURRENT_SOURCE_DIR}/tests/cxx_compile.cpp)
        set_target_properties(cxx_compile PROPERTIES
            CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
        phong_quick_build(cxx_compile)
    endif()
endif()
