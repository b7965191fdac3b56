#include "solver/rwm/solute_ledger.hpp"

#include <sstream>

#include "solver/rwm/solute_domain.hpp"

namespace rwmi {

std::uint64_t SoluteLedger::left_total() const {
  std::uint64_t total = 0;
  for (auto n : left) total += n;
  return total;
}

std::string SoluteLedger::summary() const {
  std::ostringstream s;
  s << "injected " << injected << " = present " << present << " + left " << left_total();
  bool any = false;
  for (int f = 0; f < 6; ++f) {
    if (left[f] == 0) continue;
    s << (any ? ", " : " (") << face_name(f) << ' ' << left[f];
    any = true;
  }
  if (any) s << ')';
  s << " + removed " << removed << ": " << (balanced() ? "balanced" : "NOT BALANCED");
  return s.str();
}

}  // namespace rwmi
