/* Root finder `isolate`: subdivide (depth first, left half first) only until an interval's
 * control polygon has exactly one sign change — then, by the Bernstein form of Descartes'
 * rule, it holds exactly one root — and solve that bracket by Illinois regula falsi to
 * ISOLATE_TOLERANCE. Intervals still ambiguous at ISOLATE_MAX_LEVEL (tangencies) report
 * their midpoint. */

float solve_bracket(float c[DEGREE + 1], float tolerance)
{
  float a = 0.0;
  float b = 1.0;
  float fa = c[0];
  float fb = c[DEGREE];
  float s = 0.5;
  int side = 0;
  for (int iter = 0; iter < ISOLATE_ITERATIONS; iter++) {
    s = (a * fb - b * fa) / (fb - fa);
    if (!(s > a && s < b)) {
      s = 0.5 * (a + b);
    }
    float fs = eval_bernstein(c, s);
    if (fs == 0.0) {
      return s;
    }
    if ((fs < 0.0) == (fa < 0.0)) {
      a = s;
      fa = fs;
      if (side == -1) {
        fb *= 0.5;
      }
      side = -1;
    }
    else {
      b = s;
      fb = fs;
      if (side == 1) {
        fa *= 0.5;
      }
      side = 1;
    }
    if (b - a < tolerance) {
      break;
    }
  }
  return s;
}

float first_root(float c[DEGREE + 1])
{
  float stack_c[DEGREE * (DEGREE + 1)];
  float stack_lo[DEGREE];
  int stack_level[DEGREE];
  int stack_changes[DEGREE];
  int sp = 0;
  float cur[DEGREE + 1] = c;
  float lo = 0.0;
  int level = 0;
  int changes = sign_changes(cur);
  if (c[0] == 0.0) {
    return 0.0;
  }
  for (int iter = 0; iter < ISOLATE_MAX_LEVEL * (DEGREE + 1); iter++) {
    if (changes == 1) {
      float width = exp2(-float(level));
      return lo + width * solve_bracket(cur, ISOLATE_TOLERANCE / width);
    }
    if (changes > 1 && level >= ISOLATE_MAX_LEVEL) {
      return lo + 0.5 * exp2(-float(level));
    }
    if (changes == 0) {
      if (sp == 0) {
        return -1.0;
      }
      sp--;
      for (int k = 0; k <= DEGREE; k++) {
        cur[k] = stack_c[sp * (DEGREE + 1) + k];
      }
      lo = stack_lo[sp];
      level = stack_level[sp];
      changes = stack_changes[sp];
      continue;
    }
    float left[DEGREE + 1];
    float right[DEGREE + 1];
    split_bernstein(cur, 0.5, left, right);
    int changes_left = sign_changes(left);
    int changes_right = sign_changes(right);
    float half_width = exp2(-float(level + 1));
    level++;
    if (changes_left > 0) {
      if (changes_right > 0 && sp < DEGREE) {
        for (int k = 0; k <= DEGREE; k++) {
          stack_c[sp * (DEGREE + 1) + k] = right[k];
        }
        stack_lo[sp] = lo + half_width;
        stack_level[sp] = level;
        stack_changes[sp] = changes_right;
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
  return -1.0;
}
