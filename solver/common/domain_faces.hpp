#pragma once
// The six faces of the box domain: one numbering and one set of names for every module that
// puts a boundary condition on them (rwm: the solute's periodic / reflecting / open faces;
// lbm: the fluid's periodic / no-slip / moving-wall / inlet / outlet faces). Face 2a is the
// low side of axis a, 2a + 1 the high side.
namespace rwmi {

enum Face : int { kXMinus = 0, kXPlus = 1, kYMinus = 2, kYPlus = 3, kZMinus = 4, kZPlus = 5 };
inline constexpr int kFaceCount = 6;

constexpr int face_axis(int face) {
  return face / 2;
}
constexpr bool is_high_face(int face) {
  return face % 2 == 1;
}

// Scene keys of the faces (e.g. fluid.boundaries.x_min) and their short names in messages.
inline constexpr const char* kFaceKeys[kFaceCount] = {"x_min", "x_max", "y_min",
                                                      "y_max", "z_min", "z_max"};
inline constexpr const char* kFaceSymbols[kFaceCount] = {"x-", "x+", "y-", "y+", "z-", "z+"};

}  // namespace rwmi
