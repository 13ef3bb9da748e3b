/* Univariate Bernstein helpers on c[0..DEGREE] (DEGREE is defined by the generator). REAL is
 * float, or double for the isolate finder's double path (ISOLATE_DOUBLE, generator.py). */

int sign_changes(REAL c[DEGREE + 1])
{
  int count = 0;
  REAL last = c[0];
  for (int k = 1; k <= DEGREE; k++) {
    if (c[k] != 0.0) {
      if (last != 0.0 && (c[k] < 0.0) != (last < 0.0)) {
        count++;
      }
      last = c[k];
    }
  }
  return count;
}

/* de Casteljau at s: the value, and the two halves' control polygons. */
REAL split_bernstein(REAL c[DEGREE + 1], REAL s, out REAL left[DEGREE + 1], out REAL right[DEGREE + 1])
{
  REAL w[DEGREE + 1] = c;
  left[0] = w[0];
  right[DEGREE] = w[DEGREE];
  for (int level = 1; level <= DEGREE; level++) {
    for (int k = 0; k <= DEGREE - level; k++) {
      w[k] = mix(w[k], w[k + 1], s);
    }
    left[level] = w[0];
    right[DEGREE - level] = w[DEGREE - level];
  }
  return w[0];
}

/* c (on [0, 1]) restricted to [a, b]: de Casteljau at b, then at a / b on the left part
 * (convex combinations: no digits lost to the interval's size). */
void interval_coefficients(REAL c[DEGREE + 1], REAL a, REAL b, out REAL part[DEGREE + 1])
{
  REAL left[DEGREE + 1];
  REAL right[DEGREE + 1];
  part = c;
  if (b < 1.0) {
    split_bernstein(part, b, left, right);
    part = left;
  }
  if (a > 0.0) {
    split_bernstein(part, a / b, left, right);
    part = right;
  }
}

REAL eval_bernstein(REAL c[DEGREE + 1], REAL s)
{
  REAL w[DEGREE + 1] = c;
  for (int level = 1; level <= DEGREE; level++) {
    for (int k = 0; k <= DEGREE - level; k++) {
      w[k] = mix(w[k], w[k + 1], s);
    }
  }
  return w[0];
}
