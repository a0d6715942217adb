// The layer check: a layer that reaches up does not build (docs/design.md
// section 1).
//
// The layers form a stack, each using only those below it:
//   numeric 0 (Eigen only; linked by ik), algebra 1, geometry 2,
//   kinematics 3, ik 4, vision 5, control 6.
// CMake compiles the sources of each layer with CGAKIN_LAYER_LEVEL=<level>
// (CMakeLists.txt, cgakin_layer()).  Every public header states its own level
// with CGAKIN_LAYER(level, name); included (directly or through another
// header) from a source of a lower layer, it stops the compilation with a
// message naming the header's layer.  Code outside the layers (tests, apps,
// benchmarks, the Python module) defines no level and may include anything.
#pragma once

#define CGAKIN_LEVEL_NUMERIC 0
#define CGAKIN_LEVEL_ALGEBRA 1
#define CGAKIN_LEVEL_GEOMETRY 2
#define CGAKIN_LEVEL_KINEMATICS 3
#define CGAKIN_LEVEL_IK 4
#define CGAKIN_LEVEL_VISION 5
#define CGAKIN_LEVEL_CONTROL 6

#ifdef CGAKIN_LAYER_LEVEL
#define CGAKIN_LAYER(level, name)                                                                         \
  static_assert(CGAKIN_LAYER_LEVEL >= (level), "cgakin layer check: a header of the " #name              \
                                                " layer is included from a source of a lower layer "      \
                                                "(each layer uses only the layers below it: docs/design.md section 1)")
#else
#define CGAKIN_LAYER(level, name) static_assert(true, "")
#endif
