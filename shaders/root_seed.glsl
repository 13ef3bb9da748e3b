/* Root finder `seed`: Seland & Dokken's recursive midpoint subdivision as written. Both halves
 * are checked for sign changes; when both have some, the right one is stored and the left one
 * followed; a half with none is a false zero and the stored work is unwound. The recursion
 * stops at SEED_MAX_LEVEL and reports the midpoint of the last interval. */

float first_root(float c[DEGREE + 1])
{
  float stack_c[SEED_STACK * (DEGREE + 1)];
  float stack_lo[SEED_STACK];
  int stack_level[SEED_STACK];
  int sp = 0;
  float cur[DEGREE + 1] = c;
  float lo = 0.0;
  int level = 0;
  if (sign_changes(cur) == 0) {
    return -1.0;
  }
  for (int iter = 0; iter < SEED_MAX_LEVEL * (SEED_STACK + 1); iter++) {
    if (level >= SEED_MAX_LEVEL) {
      return lo + 0.5 * exp2(-float(level));
    }
    float left[DEGREE + 1];
    float right[DEGREE + 1];
    split_bernstein(cur, 0.5, left, right);
    int changes_left = sign_changes(left);
    int changes_right = sign_changes(right);
    float half_width = exp2(-float(level + 1));
    if (changes_left > 0) {
      if (changes_right > 0 && sp < SEED_STACK) {
        for (int k = 0; k <= DEGREE; k++) {
          stack_c[sp * (DEGREE + 1) + k] = right[k];
        }
        stack_lo[sp] = lo + half_width;
        stack_level[sp] = level + 1;
        sp++;
      }
      cur = left;
      level++;
    }
    else if (changes_right > 0) {
      cur = right;
      lo += half_width;
      level++;
    }
    else {
      if (sp == 0) {
        return -1.0;
      }
      sp--;
      for (int k = 0; k <= DEGREE; k++) {
        cur[k] = stack_c[sp * (DEGREE + 1) + k];
      }
      lo = stack_lo[sp];
      level = stack_level[sp];
    }
  }
  return -1.0;
}
