// build_bits.c compiled as C++ (see there): the same lines as the C builds.
#include "build_bits.c"
