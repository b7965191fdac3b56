#pragma once
// The D3Q19 lattice (paper §2.3) as constant data: discrete velocities e_i, weights w_i and
// opposite directions. Directions 1..18 come in opposite pairs (2p+1, 2p+2), p = 0..8, so that
// e_{2p+2} = -e_{2p+1}; the pair form is what the two-relaxation-time split uses.
namespace rwmi::lbm {

inline constexpr int kQ = 19;
inline constexpr int kPairs = 9;
inline constexpr double kCs2 = 1.0 / 3.0;  // lattice speed of sound squared

inline constexpr int kE[kQ][3] = {{0, 0, 0},  // rest
                                  {1, 0, 0}, {-1, 0, 0},  {0, 1, 0},  {0, -1, 0},
                                  {0, 0, 1}, {0, 0, -1},                            // faces
                                  {1, 1, 0}, {-1, -1, 0}, {1, -1, 0}, {-1, 1, 0},   // xy edges
                                  {1, 0, 1}, {-1, 0, -1}, {1, 0, -1}, {-1, 0, 1},   // xz edges
                                  {0, 1, 1}, {0, -1, -1}, {0, 1, -1}, {0, -1, 1}};  // yz edges

inline constexpr double kW[kQ] = {1.0 / 3.0,  1.0 / 18.0, 1.0 / 18.0, 1.0 / 18.0, 1.0 / 18.0,
                                  1.0 / 18.0, 1.0 / 18.0, 1.0 / 36.0, 1.0 / 36.0, 1.0 / 36.0,
                                  1.0 / 36.0, 1.0 / 36.0, 1.0 / 36.0, 1.0 / 36.0, 1.0 / 36.0,
                                  1.0 / 36.0, 1.0 / 36.0, 1.0 / 36.0, 1.0 / 36.0};

inline constexpr int kOpp[kQ] = {0, 2, 1, 4, 3, 6, 5, 8, 7, 10, 9, 12, 11, 14, 13, 16, 15, 18, 17};

}  // namespace rwmi::lbm
