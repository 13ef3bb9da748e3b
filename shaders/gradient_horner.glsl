/* Dual numbers (value, gradient in q) for the Horner scheme at one point. */
vec4 dual_times(vec4 u, float value, vec3 grad)
{
  return vec4(u.x * value, u.yzw * value + u.x * grad);
}

vec4 dual_add(vec4 a, vec4 b, float weight)
{
  return a + weight * b;
}

vec4 dual_constant(float value)
{
  return vec4(value, 0.0, 0.0, 0.0);
}

/* @template horner_point.glsl NUM=vec4 NAME=dual_at TIMES=dual_times ADD=dual_add CONSTANT=dual_constant */

/* Gradient of f in q at q. */
vec3 gradient_q(vec3 q)
{
  return dual_at(q).yzw;
}
