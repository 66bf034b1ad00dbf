#pragma once
// exp(A) for a small fixed-size matrix, by scaling and squaring with a Taylor series.
//
// Used at configuration time to discretise the simulated plant exactly (zero-order hold), on
// the host and inside the QEMU image alike. Only +, -, *, / are used, so with contraction off
// both boards get the same bits. The scaling brings ||A|| / 2^s below 1/2, where 18 Taylor
// terms leave a truncation error below 2^-60 relative.
namespace rths {

template <int N>
void matrix_exponential(const double (&a)[N][N], int n, double (&result)[N][N]) {
  double norm = 0.0;  // infinity norm
  for (int i = 0; i < n; ++i) {
    double row = 0.0;
    for (int j = 0; j < n; ++j) row += a[i][j] < 0 ? -a[i][j] : a[i][j];
    if (row > norm) norm = row;
  }
  int squarings = 0;
  double scale = 1.0;
  // At most 1100 halvings (the whole exponent range of a double): an infinite or NaN norm ends
  // the loop too, and the result, not finite, is refused by the caller.
  while (norm * scale > 0.5 && squarings < 1100) {
    scale *= 0.5;
    ++squarings;
  }
  double scaled[N][N], term[N][N], next[N][N];
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      scaled[i][j] = a[i][j] * scale;
      term[i][j] = i == j ? 1.0 : 0.0;
      result[i][j] = term[i][j];
    }
  for (int order = 1; order <= 18; ++order) {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        double sum = 0.0;
        for (int k = 0; k < n; ++k) sum += term[i][k] * scaled[k][j];
        next[i][j] = sum / double(order);
      }
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        term[i][j] = next[i][j];
        result[i][j] += term[i][j];
      }
  }
  for (int s = 0; s < squarings; ++s) {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        double sum = 0.0;
        for (int k = 0; k < n; ++k) sum += result[i][k] * result[k][j];
        next[i][j] = sum;
      }
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) result[i][j] = next[i][j];
  }
}

}  // namespace rths
