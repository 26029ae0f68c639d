# subdirectory_export.cmake - a project that add_subdirectory()s phong and
# install(EXPORT)s a library of its own linking phong::phong must configure,
# generate, build and install without PHONG_INSTALL, installing nothing of
# phong; its exported targets name phong::phong, which its users get from
# find_package(phong). Run by ctest:
#     cmake -DSOURCE_DIR=.. -DWORK_DIR=.. -DCC=.. -P subdirectory_export.cmake
set(src ${WORK_DIR}/src)
set(bin ${WORK_DIR}/build)
set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${src})
file(WRITE ${src}/CMakeLists.txt "cmake_minimum_required(VERSION 3.20)
project(consumer C)
add_subdirectory(\"${SOURCE_DIR}\" phong)
add_library(mylib STATIC mylib.c)
target_link_libraries(mylib PUBLIC phong::phong)
install(TARGETS mylib EXPORT myTargets)
install(EXPORT myTargets NAMESPACE my:: DESTINATION lib/cmake/my)
")
# phong_v3 is inline: the library needs phong's include path, not its implementation
file(WRITE ${src}/mylib.c "#include \"phong.h\"\nfloat mylib_x(void) { return phong_v3(3, 4, 0).x; }\n")

execute_process(COMMAND ${CMAKE_COMMAND} -S ${src} -B ${bin} -DCMAKE_C_COMPILER=${CC}
                        -DCMAKE_BUILD_TYPE=Debug
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the consumer did not configure and generate (${rc}):\n${out}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${bin} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the consumer did not build (${rc}):\n${out}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --install ${bin} --prefix ${prefix}
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the consumer did not install (${rc})")
endif()
file(GLOB_RECURSE installed RELATIVE ${prefix} ${prefix}/*)
foreach(f IN LISTS installed)
    if(f MATCHES "phong")
        message(FATAL_ERROR "installed without PHONG_INSTALL: ${f}")
    endif()
endforeach()
file(READ ${prefix}/lib/cmake/my/myTargets.cmake targets)
if(NOT targets MATCHES "INTERFACE_LINK_LIBRARIES \"phong::phong\"")
    message(FATAL_ERROR "myTargets.cmake does not name phong::phong:\n${targets}")
endif()
file(REMOVE_RECURSE ${WORK_DIR})
