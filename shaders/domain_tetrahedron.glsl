/* Domain: one tetrahedron enclosing the view volume (the seed's). */

#define MAX_PIECES 1

int domain_route()
{
  return 0;
}

int route_block(int route, vec3 q)
{
  return 0;
}

int locate_tetrahedron(vec3 q)
{
  return 0;
}

/* No inner planes: the segment is one piece. */
float next_cut(Ray ray, int route, float t, float t1)
{
  return t1;
}
