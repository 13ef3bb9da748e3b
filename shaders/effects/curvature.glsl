/* Effect `curvature`: Gaussian or mean curvature as colour (options.w = 1: mean). The Hessian
 * comes from the Horner scheme of gradient_q (horner_point.glsl) run on second-order jets
 * (value, gradient, Hessian in q); then (Goldman, CAGD 22, 2005)
 *   K = (grad f)^T adj(H) grad f / |grad f|^4,
 *   H = (|grad f|^2 trace(H) - (grad f)^T H grad f) / (2 |grad f|^3)
 * in q (H > 0 where the surface bends away from grad f, as a sphere |p|^2 - r^2 does: 1/r),
 * divided by the object's scale (squared for K) for world units (uniform scale assumed).
 * Colour: red for positive, blue for negative, linear in the value / effect_params.z,
 * clamped at +-1. */

struct Jet {
  float v;
  vec3 g;
  mat3 h;
};

Jet jet_times(Jet u, float value, vec3 grad)
{
  Jet r;
  r.v = u.v * value;
  r.g = u.g * value + u.v * grad;
  r.h = u.h * value + outerProduct(u.g, grad) + outerProduct(grad, u.g);
  return r;
}

Jet jet_add(Jet a, Jet b, float weight)
{
  a.v += weight * b.v;
  a.g += weight * b.g;
  a.h += weight * b.h;
  return a;
}

Jet jet_constant(float value)
{
  Jet r;
  r.v = value;
  r.g = vec3(0.0);
  r.h = mat3(0.0);
  return r;
}

/* @template horner_point.glsl NUM=Jet NAME=hessian_jet TIMES=jet_times ADD=jet_add CONSTANT=jet_constant COEF=weighted_coefficient */

float curvature(vec3 q)
{
  Jet j = hessian_jet(q);
  vec3 g = j.g;
  mat3 h = j.h;
  /* adjugate of the symmetric Hessian */
  mat3 adj = mat3(h[1][1] * h[2][2] - h[1][2] * h[2][1], h[0][2] * h[2][1] - h[0][1] * h[2][2],
                  h[0][1] * h[1][2] - h[0][2] * h[1][1], h[1][2] * h[2][0] - h[1][0] * h[2][2],
                  h[0][0] * h[2][2] - h[0][2] * h[2][0], h[0][2] * h[1][0] - h[0][0] * h[1][2],
                  h[1][0] * h[2][1] - h[1][1] * h[2][0], h[0][1] * h[2][0] - h[0][0] * h[2][1],
                  h[0][0] * h[1][1] - h[0][1] * h[1][0]);
  float len2 = dot(g, g);
  float scale = length(surf.world_from_q[0].xyz);
  if (!(len2 > 0.0)) {
    return 0.0;
  }
  if (surf.options.w > 0.5) {
    float trace = h[0][0] + h[1][1] + h[2][2];
    return (len2 * trace - dot(g, h * g)) / (2.0 * len2 * sqrt(len2)) / scale;
  }
  return dot(g, adj * g) / (len2 * len2) / (scale * scale);
}

vec3 effect_curvature(Hit hit, vec3 color)
{
  if (hit.cap) {
    return color;
  }
  float k = clamp(curvature(hit.q) / surf.effect_params.z, -1.0, 1.0);
  return vec3(0.5 + 0.5 * k, 0.5, 0.5 - 0.5 * k);
}
