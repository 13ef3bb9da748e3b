/* Domain: the tetrahedra holding the Bernstein form, chosen per surface and per view by
 * addon/shadergen/uniforms.py and told by surf.domain:
 *   x = 1          one enclosing tetrahedron (block 0);
 *   x = 5, y = 0   the cube max|q_i| <= 1 as five: a regular one on the even corners (block 4)
 *                  and four corner ones (corner m where dot(CUBE_CORNERS[m], q) >= 1);
 *   y = 1          the fan (addon/core/fan.py): x wedges of a bipyramid around an axis through
 *                  the eye (blocks 0 .. x-1), cut by the x/2 planes through it whose normals
 *                  are fan_planes. A ray from the eye stays in one wedge.
 *   w > 0          inside the ball |q| < w the surface is read from its monomial form instead
 *                  (addon/core/inner.py: better conditioned there), the last block.
 * A route is how one ray (or point) is cut into pieces; each piece lies in one tetrahedron
 * (or the inner ball). A ray crosses at most four inner planes and the inner sphere twice, so
 * it has at most seven pieces. */

const vec3 CUBE_CORNERS[4] = vec3[4](vec3(-1.0, -1.0, -1.0), vec3(-1.0, 1.0, 1.0), vec3(1.0, -1.0, 1.0),
                                     vec3(1.0, 1.0, -1.0));
#define MAX_PIECES 7
#define INNER_BLOCK (TETRAHEDRA - 1)
#ifndef ISOLATE_INNER
#define ISOLATE_INNER 1 /* isolate's knob (0: no inner ball, for comparison); on elsewhere */
#endif
#define ROUTE_ONE 0
#define ROUTE_CUBE 1
#define ROUTE_FAN 2

bool fan_domain()
{
  return surf.domain.y > 0.5;
}

int fan_wedges()
{
  return int(surf.domain.x + 0.5);
}

/* The route of every ray and point: it depends on the surface and the view only. */
int domain_route()
{
  return fan_domain() ? ROUTE_FAN : (surf.domain.x < 1.5 ? ROUTE_ONE : ROUTE_CUBE);
}

float inner_radius()
{
  return ISOLATE_INNER != 0 ? surf.domain.w : 0.0;
}

int route_block(int route, vec3 q)
{
  if (dot(q, q) < inner_radius() * inner_radius()) {
    return INNER_BLOCK;
  }
  if (route == ROUTE_ONE) {
    return 0;
  }
  if (route == ROUTE_FAN) {
    /* Plane m is at angle pi m / P (P = wedges / 2) and dot(q, normal m) = r sin(angle - pi m / P):
     * with c of them non-negative, wedge c - 1 in the half where plane 0's is, else 2P - 1 - c. */
    int planes = fan_wedges() / 2;
    int c = 0;
    for (int m = 0; m < 4 && m < planes; m++) {
      c += dot(q, surf.fan_planes[m].xyz) >= 0.0 ? 1 : 0;
    }
    return dot(q, surf.fan_planes[0].xyz) >= 0.0 ? c - 1 : 2 * planes - 1 - c;
  }
  for (int m = 0; m < 4; m++) {
    if (dot(CUBE_CORNERS[m], q) > 1.0) {
      return m;
    }
  }
  return 4;
}

int locate_tetrahedron(vec3 q)
{
  return route_block(domain_route(), q);
}

/* Inner plane m of a route as dot(normal, q) = offset: the cube's four corner planes, or the
 * fan's planes through its axis at angles 2 pi m / wedges. */
vec4 route_plane(int route, int m)
{
  if (route == ROUTE_FAN) {
    return vec4(surf.fan_planes[m].xyz, 0.0);
  }
  return vec4(CUBE_CORNERS[m], 1.0);
}

/* Where the ray next crosses an inner plane or the inner sphere after t, or t1: a piece ends
 * there. */
float next_cut(Ray ray, int route, float t, float t1)
{
  float cut = t1;
  float enter;
  float leave;
  if (inner_radius() > 0.0 && sphere_crossings(ray, inner_radius(), enter, leave)) {
    cut = enter > t ? min(cut, enter) : (leave > t ? min(cut, leave) : cut);
  }
  int planes = route == ROUTE_ONE ? 0 : (route == ROUTE_FAN ? fan_wedges() / 2 : 4);
  for (int m = 0; m < 4 && m < planes; m++) {
    vec4 plane = route_plane(route, m);
    float rate = dot(plane.xyz, ray.dir);
    if (rate != 0.0) {
      float crossing = (plane.w - dot(plane.xyz, ray.start)) / rate;
      if (crossing > t && crossing < cut) {
        cut = crossing;
      }
    }
  }
  return cut;
}
