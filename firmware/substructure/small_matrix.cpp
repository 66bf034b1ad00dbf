#include "firmware/substructure/small_matrix.hpp"

#include "firmware/core/value_checks.hpp"

namespace rths {

bool invert_small_matrix(int n, const SmallMatrix& a, SmallMatrix& inverse) {
  double work[kMaxDofs][kMaxDofs];
  double largest = 0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      work[i][j] = a[i][j];
      inverse[i][j] = i == j ? 1.0 : 0.0;
      if (magnitude(a[i][j]) > largest) largest = magnitude(a[i][j]);
    }
  }
  if (!(largest > 0)) return false;
  for (int column = 0; column < n; ++column) {
    int pivot = column;
    for (int row = column + 1; row < n; ++row)
      if (magnitude(work[row][column]) > magnitude(work[pivot][column])) pivot = row;
    if (!(magnitude(work[pivot][column]) > 1e-13 * largest)) return false;
    if (pivot != column) {
      for (int j = 0; j < n; ++j) {
        const double w = work[column][j];
        work[column][j] = work[pivot][j];
        work[pivot][j] = w;
        const double v = inverse[column][j];
        inverse[column][j] = inverse[pivot][j];
        inverse[pivot][j] = v;
      }
    }
    const double scale = 1.0 / work[column][column];
    for (int j = 0; j < n; ++j) {
      work[column][j] *= scale;
      inverse[column][j] *= scale;
    }
    for (int row = 0; row < n; ++row) {
      if (row == column) continue;
      const double factor = work[row][column];
      if (factor == 0.0) continue;
      for (int j = 0; j < n; ++j) {
        work[row][j] -= factor * work[column][j];
        inverse[row][j] -= factor * inverse[column][j];
      }
    }
  }
  return true;
}

}  // namespace rths
