/* phong_impl.c - the one file that compiles phong.h's implementation, in its
 * default configuration. The example programs and the test suites that need
 * no configuration of their own link it (CMake target phong_impl) instead of
 * each compiling the whole library again. */
#define PHONG_IMPLEMENTATION
#include "phong.h"
