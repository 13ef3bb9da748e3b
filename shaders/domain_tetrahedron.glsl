/* Domain: one tetrahedron enclosing the view volume (the seed's). */

int locate_tetrahedron(vec3 q)
{
  return 0;
}

int domain_cuts(Ray ray, float t0, float t1, out float cuts[6])
{
  cuts[0] = t0;
  cuts[1] = t1;
  return 2;
}
