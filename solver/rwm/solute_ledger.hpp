#pragma once
// Solute bookkeeping: every particle ever injected is present, has left through an open face, or
// was removed by a coupling rule (e.g. found inside a solid at the first step, paper Fig. 2 case
// II). The check is exact integer arithmetic.
#include <array>
#include <cstdint>
#include <string>

namespace rwmi {

struct SoluteLedger {
  std::uint64_t injected = 0;
  std::uint64_t present = 0;
  std::array<std::uint64_t, 6> left = {0, 0, 0, 0, 0, 0};  // per face x-, x+, y-, y+, z-, z+
  std::uint64_t removed = 0;

  void record_injected(std::uint64_t n) { injected += n; }
  void record_left(int face, std::uint64_t n) { left[face] += n; }
  void record_removed(std::uint64_t n) { removed += n; }
  void set_present(std::uint64_t n) { present = n; }

  std::uint64_t left_total() const;
  bool balanced() const { return injected == present + left_total() + removed; }
  // e.g. "injected 1000000 = present 999000 + left 1000 (x+ 1000) + removed 0: balanced"
  std::string summary() const;
};

}  // namespace rwmi
