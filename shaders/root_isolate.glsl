/* Root finder `isolate`: subdivide (depth first, left half first) only until an interval's
 * control polygon has exactly one sign change — then, by the Bernstein form of Descartes'
 * rule, it holds exactly one root — and solve that bracket by safeguarded Newton to
 * ISOLATE_TOLERANCE. Intervals still ambiguous at ISOLATE_MAX_LEVEL (tangencies) report
 * their midpoint. */

/* f and f' at s by de Casteljau: the last level's two points give f' = d (w1 - w0). */
REAL eval_with_slope(REAL c[DEGREE + 1], REAL s, out REAL slope)
{
  REAL w[DEGREE + 1] = c;
  for (int level = 1; level < DEGREE; level++) {
    for (int k = 0; k <= DEGREE - level; k++) {
      w[k] = mix(w[k], w[k + 1], s);
    }
  }
  slope = REAL(DEGREE) * (w[1] - w[0]);
  return mix(w[0], w[1], s);
}

/* The one root in (0, 1): Newton from the chord's zero, kept inside the bracket [a, b] that
 * the signs of f maintain; a step that would leave it bisects instead (so it converges
 * quadratically near the root and never worse than bisection). */
REAL solve_bracket(REAL c[DEGREE + 1], REAL tolerance)
{
  REAL a = 0.0;
  REAL b = 1.0;
  bool negative_at_a = c[0] < 0.0;
  REAL s = c[0] / (c[0] - c[DEGREE]);
  for (int iter = 0; iter < ISOLATE_ITERATIONS; iter++) {
    REAL slope;
    REAL value = eval_with_slope(c, s, slope);
    if (value == 0.0) {
      return s;
    }
    if ((value < 0.0) == negative_at_a) {
      a = s;
    }
    else {
      b = s;
    }
    REAL next = s - value / slope;
    if (!(next > a && next < b)) {
      next = 0.5 * (a + b);
    }
    if (abs(next - s) < tolerance || b - a < tolerance) {
      return next;
    }
    s = next;
  }
  return s;
}

REAL first_root(REAL c[DEGREE + 1])
{
#if ISOLATE_FLOOR
  /* The bench's floor (bench/performance.py): the coefficients' cost alone. Their sum is what
   * it returns, so that the compiler keeps them (a constant result would let it drop them); the
   * ray then ends as a miss (trace.glsl). */
  REAL sum = c[0];
  for (int k = 1; k <= DEGREE; k++) {
    sum += c[k];
  }
  return sum;
#endif
  /* Intervals still to search, right siblings pushed on the way down: their start and level
   * only. A pop derives an interval's coefficients again from the ray's (interval_coefficients):
   * a stack of d + 1 coefficients an entry, read and written at a run-time index, cost 11-17%
   * of the frame at degrees 8-12 on llvmpipe, which runs both sides of every branch. */
  REAL stack_lo[DEGREE];
  int stack_level[DEGREE];
  int sp = 0;
  REAL cur[DEGREE + 1] = c;
  REAL lo = 0.0;
  int level = 0;
  int changes = sign_changes(cur);
  if (c[0] == 0.0) {
    return REAL(0.0);
  }
  for (int iter = 0; iter < ISOLATE_MAX_LEVEL * (DEGREE + 1); iter++) {
    if (changes == 1) {
      REAL width = exp2(-float(level));
      return lo + width * solve_bracket(cur, ISOLATE_TOLERANCE / width);
    }
    if (changes > 1 && level >= ISOLATE_MAX_LEVEL) {
      return lo + 0.5 * exp2(-float(level));
    }
    if (changes == 0) {
      if (sp == 0) {
        return REAL(-1.0);
      }
      sp--;
      lo = stack_lo[sp];
      level = stack_level[sp];
      interval_coefficients(c, lo, lo + exp2(-float(level)), cur);
      changes = sign_changes(cur);
      continue;
    }
    REAL left[DEGREE + 1];
    REAL right[DEGREE + 1];
    split_bernstein(cur, 0.5, left, right);
    int changes_left = sign_changes(left);
    int changes_right = sign_changes(right);
    REAL half_width = exp2(-float(level + 1));
    level++;
    if (changes_left > 0) {
      if (changes_right > 0 && sp < DEGREE) {
        stack_lo[sp] = lo + half_width;
        stack_level[sp] = level;
        sp++;
      }
      cur = left;
      changes = changes_left;
    }
    else {
      cur = right;
      lo += half_width;
      changes = changes_right;
    }
  }
  return REAL(-1.0);
}
