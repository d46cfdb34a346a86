// Stage 5c: the symmetry group of the symmetries found: which element the composition of any two
// is, each element's order, and the group's name.
#pragma once
#include <string>
#include <vector>

namespace gisym {

struct SymmetryGroup {
  std::vector<int> elements;               // candidate indices of its elements, the identity aside
  std::vector<int> orientation;            // per element: -1 reverses orientation, +1 keeps it
  std::vector<bool> fixes_curve;           // per element: leaves a curve in place (a mirror does; a rotation only points)
  std::vector<std::vector<int>> product;   // product[i][j]: the element that is element i o element j
                                           // (-1: the identity; -2: none found)
  std::vector<std::vector<double>> match;  // ... and the share of the queries where the two maps agree
  std::vector<int> orders;                 // per element: the least p with its p-th power the identity (0: none)
  bool closed = false;                     // every product is an element or the identity
  std::string name;                        // Schoenflies name, or "unrecognised" (set by classify_group)
  int order() const { return static_cast<int>(product.size()) + 1; }
};

// From product, orientation and fixes_curve: orders, closed and name. The name is that of the
// point group with the same rotations (the elements keeping orientation) and the same number of
// mirrors (the orientation-reversing involutions that fix a curve): C1, Cs, Ci, Cn, Cnv, Cnh,
// S2n, Dn, Dnh, Dnd, T, Td, Th, O, Oh, I, Ih; "unrecognised" when the table is not closed or no
// point group fits.
void classify_group(SymmetryGroup& group);

}  // namespace gisym
