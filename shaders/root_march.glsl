/* Root finder `march`: what most shader demos do. Sample the ray's polynomial at MARCH_STEPS
 * equal steps, bisect the first step whose ends differ in sign MARCH_BISECTIONS times. Fast,
 * but it misses root pairs closer than a step and tangencies. */

float first_root(float c[DEGREE + 1])
{
  float previous = c[0];
  if (previous == 0.0) {
    return 0.0;
  }
  float step = 1.0 / float(MARCH_STEPS);
  for (int i = 1; i <= MARCH_STEPS; i++) {
    float s = float(i) * step;
    float value = (i == MARCH_STEPS) ? c[DEGREE] : eval_bernstein(c, s);
    if (value == 0.0) {
      return s;
    }
    if ((value < 0.0) != (previous < 0.0)) {
      float a = s - step;
      float b = s;
      float fa = previous;
      for (int k = 0; k < MARCH_BISECTIONS; k++) {
        float m = 0.5 * (a + b);
        float fm = eval_bernstein(c, m);
        if ((fm < 0.0) == (fa < 0.0)) {
          a = m;
          fa = fm;
        }
        else {
          b = m;
        }
      }
      return 0.5 * (a + b);
    }
    previous = value;
  }
  return -1.0;
}
