#include "gisym/symmetry_group.h"

#include <algorithm>

namespace gisym {
namespace {

// The rotations' group (the identity and the elements keeping orientation): its name, or "".
std::string rotation_group_name(const SymmetryGroup& g) {
  int h = 1, largest = 1;
  std::vector<int> of_order(g.orders.size() + 2, 0);  // rotations per order
  for (size_t i = 0; i < g.product.size(); ++i) {
    if (g.orientation[i] < 0) continue;
    ++h;
    const int p = g.orders[i];
    if (p <= 0 || p >= static_cast<int>(of_order.size())) return "";
    ++of_order[static_cast<size_t>(p)];
    largest = std::max(largest, p);
  }
  if (h == 1) return "C1";
  if (largest == h) return "C" + std::to_string(h);
  // Dihedral D_m: a rotation of order m and m half-turns about axes across it (one more when m is even).
  const int m = h / 2;
  if (h % 2 == 0 && largest == m && of_order[2] >= m) return "D" + std::to_string(m);
  if (h == 12 && largest == 3 && of_order[3] == 8) return "T";
  if (h == 24 && largest == 4 && of_order[4] == 6 && of_order[3] == 8) return "O";
  if (h == 60 && largest == 5 && of_order[5] == 24) return "I";
  return "";
}

}  // namespace

void classify_group(SymmetryGroup& g) {
  const size_t n = g.product.size();
  g.orders.assign(n, 0);
  g.closed = true;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) g.closed = g.closed && g.product[i][j] != -2;
  for (size_t i = 0; i < n; ++i) {
    int power = static_cast<int>(i);  // element i to the p-th
    for (int p = 2; p <= static_cast<int>(n) + 1; ++p) {
      power = g.product[static_cast<size_t>(power)][i];
      if (power == -1) {
        g.orders[i] = p;
        break;
      }
      if (power < 0) break;
    }
  }
  g.name = "unrecognised";
  if (!g.closed || std::count(g.orders.begin(), g.orders.end(), 0) > 0) return;
  const std::string rotations = rotation_group_name(g);
  if (rotations.empty()) return;
  int reversing = 0, mirrors = 0;
  for (size_t i = 0; i < n; ++i) {
    if (g.orientation[i] > 0) continue;
    ++reversing;
    if (g.orders[i] == 2 && g.fixes_curve[i]) ++mirrors;
  }
  const int h = g.order() - reversing;
  if (reversing == 0) {
    g.name = rotations;
    return;
  }
  if (reversing != h) return;  // the rotations are half of the group
  const char kind = rotations[0];
  const int k = rotations.size() > 1 && kind != 'T' && kind != 'O' && kind != 'I' ? std::stoi(rotations.substr(1)) : 0;
  const std::string nk = std::to_string(k);
  if (rotations == "C1") g.name = mirrors == 1 ? "Cs" : "Ci";
  else if (kind == 'C') g.name = mirrors == k ? "C" + nk + "v" : mirrors == 1 ? "C" + nk + "h" : mirrors == 0 ? "S" + std::to_string(2 * k) : g.name;
  else if (kind == 'D') g.name = mirrors == k + 1 ? "D" + nk + "h" : mirrors == k ? "D" + nk + "d" : g.name;
  else if (rotations == "T") g.name = mirrors == 6 ? "Td" : mirrors == 3 ? "Th" : g.name;
  else if (rotations == "O") g.name = mirrors == 9 ? "Oh" : g.name;
  else if (rotations == "I") g.name = mirrors == 15 ? "Ih" : g.name;
}

}  // namespace gisym
