/* Effect `curvature`: Gaussian or mean curvature as colour (options.w = 1: mean). The Hessian
 * comes from the Horner scheme of gradient_q run on second-order jets (value, gradient,
 * Hessian in q); then (Goldman, CAGD 22, 2005)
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

Jet hessian_jet(vec3 q)
{
  int d = surface_degree();
  int total = (d + 1) * (d + 2) * (d + 3) / 6;
  int block = locate_tetrahedron(q);
  vec4 beta = barycentric(block, q);
  mat4 m = surf.bary_from_q[block];
  vec3 grad1 = vec3(m[0][0], m[1][0], m[2][0]);
  vec3 grad2 = vec3(m[0][1], m[1][1], m[2][1]);
  vec3 grad3 = vec3(m[0][2], m[1][2], m[2][2]);
  vec3 grad4 = vec3(m[0][3], m[1][3], m[2][3]);
  Jet outer = jet_constant(0.0);
  float choose1 = 1.0;
  for (int a1 = d; a1 >= 0; a1--) {
    int n1 = d - a1;
    int plane = total - (n1 + 1) * (n1 + 2) * (n1 + 3) / 6;
    Jet mid = jet_constant(0.0);
    float choose2 = 1.0;
    for (int a2 = n1; a2 >= 0; a2--) {
      int n2 = n1 - a2;
      int row = plane + (n1 + 1) * (n1 + 2) / 2 - (n2 + 1) * (n2 + 2) / 2;
      float choose3 = 1.0;
      Jet inner = jet_constant(weighted_coefficient(block, row + n2, choose1 * choose2));
      Jet power4 = jet_constant(1.0);
      for (int a3 = n2 - 1; a3 >= 0; a3--) {
        inner = jet_times(inner, beta.z, grad3);
        power4 = jet_times(power4, beta.w, grad4);
        choose3 = choose3 * float(a3 + 1) / float(n2 - a3);
        inner = jet_add(inner, power4, weighted_coefficient(block, row + a3, choose1 * choose2 * choose3));
      }
      mid = jet_add(jet_times(mid, beta.y, grad2), inner, 1.0);
      choose2 = choose2 * float(a2) / float(n1 - a2 + 1);
    }
    outer = jet_add(jet_times(outer, beta.x, grad1), mid, 1.0);
    choose1 = choose1 * float(a1) / float(d - a1 + 1);
  }
  return outer;
}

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
