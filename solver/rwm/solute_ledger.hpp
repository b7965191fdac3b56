#pragma once
// Solute bookkeeping: every particle ever injected is present, has left through an open face, or
// was removed by a coupling rule (e.g. found inside a solid at the first step, paper Fig. 2 case
// II). `present` is a counted quantity, never copied from the storage: injections add to it,
// exits and removals subtract from it. The check is then an independent, exact integer
// comparison of the count with the number of particles actually stored (matches()): a particle
// that disappears from (or appears in) the storage without a ledger entry is detected.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace rwmi {

struct SoluteLedger {
  std::uint64_t injected = 0;
  std::uint64_t present = 0;
  std::array<std::uint64_t, 6> left = {0, 0, 0, 0, 0, 0};  // per face x-, x+, y-, y+, z-, z+
  std::uint64_t removed = 0;
  // Set when an exit or removal of more particles than present was recorded (present is then
  // clamped at 0): a bookkeeping bug that balanced() reports.
  bool underflow = false;

  void record_injected(std::uint64_t n) {
    injected += n;
    present += n;
  }
  void record_left(int face, std::uint64_t n) {
    left[face] += n;
    take_from_present(n);
  }
  void record_removed(std::uint64_t n) {
    removed += n;
    take_from_present(n);
  }

  std::uint64_t left_total() const;
  // The identity injected = present + left + removed (exact integers, no underflow).
  bool balanced() const { return !underflow && injected == present + left_total() + removed; }
  // balanced() and the counted `present` equals the number of particles stored.
  bool matches(std::size_t stored) const {
    return balanced() && present == static_cast<std::uint64_t>(stored);
  }
  // e.g. "injected 1000000 = present 999000 + left 1000 (x+ 1000) + removed 0: balanced"
  std::string summary() const;

 private:
  void take_from_present(std::uint64_t n) {
    if (n > present) {
      underflow = true;
      present = 0;
    } else {
      present -= n;
    }
  }
};

}  // namespace rwmi
