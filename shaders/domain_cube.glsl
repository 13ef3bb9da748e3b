/* Domain: the cube max|q_i| <= 1 as five tetrahedra, unless surf.domain.x says one enclosing
 * tetrahedron suffices for this surface (then block 0 holds it). The five: a regular one on
 * the even corners and four corner ones (corner m where dot(CUBE_CORNERS[m], q) >= 1);
 * block 4 is the central one.
 * A ray's segment is cut where it crosses the four planes, each piece searched in order. */

const vec3 CUBE_CORNERS[4] = vec3[4](vec3(-1.0, -1.0, -1.0), vec3(-1.0, 1.0, 1.0), vec3(1.0, -1.0, 1.0),
                                     vec3(1.0, 1.0, -1.0));

int locate_tetrahedron(vec3 q)
{
  if (surf.domain.x < 1.5) {
    return 0;
  }
  for (int m = 0; m < 4; m++) {
    if (dot(CUBE_CORNERS[m], q) > 1.0) {
      return m;
    }
  }
  return 4;
}

int domain_cuts(Ray ray, float t0, float t1, out float cuts[6])
{
  cuts[0] = t0;
  int n = 1;
  for (int m = 0; m < 4 && surf.domain.x > 1.5; m++) {
    float rate = dot(CUBE_CORNERS[m], ray.dir);
    if (rate != 0.0) {
      float t = (1.0 - dot(CUBE_CORNERS[m], ray.start)) / rate;
      if (t > t0 && t < t1) {
        cuts[n] = t;
        n++;
      }
    }
  }
  /* insertion sort of the inner cuts */
  for (int i = 2; i < n; i++) {
    float value = cuts[i];
    int j = i - 1;
    while (j >= 1 && cuts[j] > value) {
      cuts[j + 1] = cuts[j];
      j--;
    }
    cuts[j + 1] = value;
  }
  cuts[n] = t1;
  return n + 1;
}
