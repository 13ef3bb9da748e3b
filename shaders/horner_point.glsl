/* A template, instantiated by the generator (read_shader) once per number type:
 * f at q with its derivatives in q, by the Horner scheme of blossom_horner.glsl at one point,
 * beta = M (q, 1), on numbers of type $NUM: $TIMES(u, value, grad) is u times a linear form of
 * that value and gradient, $ADD(a, b, w) is a + w b, $CONSTANT(v) a constant, $COEF(block, index,
 * multinomial) the coefficient (horner_common.glsl). */
$NUM $NAME(vec3 q)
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
  $NUM outer = $CONSTANT(0.0);
  float choose1 = 1.0;
  for (int a1 = d; a1 >= 0; a1--) {
    int n1 = d - a1;
    int plane = total - (n1 + 1) * (n1 + 2) * (n1 + 3) / 6;
    $NUM mid = $CONSTANT(0.0);
    float choose2 = 1.0;
    for (int a2 = n1; a2 >= 0; a2--) {
      int n2 = n1 - a2;
      int row = plane + (n1 + 1) * (n1 + 2) / 2 - (n2 + 1) * (n2 + 2) / 2;
      float choose3 = 1.0;
      $NUM inner = $CONSTANT($COEF(block, row + n2, choose1 * choose2));
      $NUM power4 = $CONSTANT(1.0);
      for (int a3 = n2 - 1; a3 >= 0; a3--) {
        inner = $TIMES(inner, beta.z, grad3);
        power4 = $TIMES(power4, beta.w, grad4);
        choose3 = choose3 * float(a3 + 1) / float(n2 - a3);
        inner = $ADD(inner, power4, $COEF(block, row + a3, choose1 * choose2 * choose3));
      }
      mid = $ADD($TIMES(mid, beta.y, grad2), inner, 1.0);
      choose2 = choose2 * float(a2) / float(n1 - a2 + 1);
    }
    outer = $ADD($TIMES(outer, beta.x, grad1), mid, 1.0);
    choose1 = choose1 * float(a1) / float(d - a1 + 1);
  }
  return outer;
}
