/* Dual numbers (value, gradient in q) for the Horner scheme at one point, in the precision of
 * the ray's search (REAL): at degree 19 and up float32 loses the gradient's sign among close
 * sheets as it loses their roots, so the double path shades in double too. */
#if ISOLATE_DOUBLE
#define DUAL dvec4
#else
#define DUAL vec4
#endif

DUAL dual_times(DUAL u, REAL value, vec3 grad)
{
  return DUAL(u.x * value, u.yzw * value + u.x * grad);
}

DUAL dual_add(DUAL a, DUAL b, REAL weight)
{
  return a + weight * b;
}

DUAL dual_constant(REAL value)
{
  return DUAL(value, 0.0, 0.0, 0.0);
}

/* @template horner_point.glsl NUM=DUAL NAME=dual_at TIMES=dual_times ADD=dual_add CONSTANT=dual_constant COEF=weighted_coefficient_exact */

/* Gradient of f in q at q. */
vec3 gradient_q(vec3 q)
{
  return vec3(dual_at(q).yzw);
}
