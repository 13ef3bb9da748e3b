/* Dual numbers (value, gradient in q) for the same Horner scheme at one point. */
vec4 dual_times(vec4 u, float value, vec3 grad)
{
  return vec4(u.x * value, u.yzw * value + u.x * grad);
}

/* Gradient of f in q at q: Horner with dual numbers, beta = M (q, 1). */
vec3 gradient_q(vec3 q)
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
  vec4 outer = vec4(0.0);
  float choose1 = 1.0;
  for (int a1 = d; a1 >= 0; a1--) {
    int n1 = d - a1;
    int plane = total - (n1 + 1) * (n1 + 2) * (n1 + 3) / 6;
    vec4 mid = vec4(0.0);
    float choose2 = 1.0;
    for (int a2 = n1; a2 >= 0; a2--) {
      int n2 = n1 - a2;
      int row = plane + (n1 + 1) * (n1 + 2) / 2 - (n2 + 1) * (n2 + 2) / 2;
      float choose3 = 1.0;
      vec4 inner = vec4(weighted_coefficient(block, row + n2, choose1 * choose2), 0.0, 0.0, 0.0);
      vec4 power4 = vec4(1.0, 0.0, 0.0, 0.0);
      for (int a3 = n2 - 1; a3 >= 0; a3--) {
        inner = dual_times(inner, beta.z, grad3);
        power4 = dual_times(power4, beta.w, grad4);
        choose3 = choose3 * float(a3 + 1) / float(n2 - a3);
        inner += (weighted_coefficient(block, row + a3, choose1 * choose2 * choose3)) * power4;
      }
      mid = dual_times(mid, beta.y, grad2) + inner;
      choose2 = choose2 * float(a2) / float(n1 - a2 + 1);
    }
    outer = dual_times(outer, beta.x, grad1) + mid;
    choose1 = choose1 * float(a1) / float(d - a1 + 1);
  }
  return outer.yzw;
}
