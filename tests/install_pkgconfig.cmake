# install_pkgconfig.cmake - `cmake --install` into a fresh prefix, then build
# the README example as an outside user would:
#     cc readme_example.c $(pkg-config --cflags --libs phong)
# and run it. Run by ctest: cmake -DBUILD_DIR=.. -DCONFIG=.. -DCC=.. -DPKG_CONFIG=..
#     -DSOURCE=.. -P install_pkgconfig.cmake
set(prefix ${BUILD_DIR}/install_pkgconfig)
file(REMOVE_RECURSE ${prefix})
# cmake --install writes install_manifest.txt; it goes again unless it was there before
set(manifest ${BUILD_DIR}/install_manifest.txt)
set(had_manifest OFF)
if(EXISTS ${manifest})
    set(had_manifest ON)
endif()

execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --config ${CONFIG} --prefix ${prefix}
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
foreach(f include/phong.h share/pkgconfig/phong.pc share/cmake/phong/phongConfig.cmake)
    if(NOT EXISTS ${prefix}/${f})
        message(FATAL_ERROR "not installed: ${f}")
    endif()
endforeach()

set(ENV{PKG_CONFIG_PATH} ${prefix}/share/pkgconfig)
set(ENV{PKG_CONFIG_LIBDIR} ${prefix}/share/pkgconfig)
execute_process(COMMAND ${PKG_CONFIG} --cflags --libs phong
                RESULT_VARIABLE rc OUTPUT_VARIABLE flags OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "pkg-config --cflags --libs phong failed (${rc})")
endif()
message(STATUS "pkg-config --cflags --libs phong: ${flags}")
if(NOT flags MATCHES "-lm")
    message(FATAL_ERROR "phong.pc has no -lm in Libs")
endif()
separate_arguments(flags UNIX_COMMAND "${flags}")

execute_process(COMMAND ${CC} ${SOURCE} ${flags} -o ${prefix}/consumer
                WORKING_DIRECTORY ${prefix} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the consumer did not compile with pkg-config's flags (${rc})")
endif()
execute_process(COMMAND ${prefix}/consumer WORKING_DIRECTORY ${prefix} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the consumer failed (${rc})")
endif()
# Passed: leave nothing behind (a failure leaves the prefix to look at).
file(REMOVE_RECURSE ${prefix})
if(NOT had_manifest)
    file(REMOVE ${manifest})
endif()
