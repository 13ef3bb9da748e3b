/* Tracing a ray through the volume: the domain's pieces in order, blossom, first root. */

/* The piece [a, b] of the ray's segment (inside one tetrahedron): false when it is empty or
 * its tetrahedron's coefficients have one sign (f cannot vanish there: skipped, f_sign is that
 * sign); else its univariate Bernstein coefficients c. */
bool piece_coefficients(Ray ray, int route, float a, float b, out REAL c[DEGREE + 1], out float f_sign)
{
  int block = route_block(route, ray.start + (0.5 * (a + b)) * ray.dir);
  f_sign = surf.block_info[block].y;
  if (!(b > a) || surf.block_info[block].x < 0.5) {
    return false;
  }
  ray_coefficients(block, barycentric(block, ray.start + a * ray.dir), barycentric(block, ray.start + b * ray.dir),
                   c);
  f_sign = float(c[0]);
  return true;
}

/* First root along the ray inside the volume; also reports f's sign where the ray enters.
 * View rays read the frustum form where it is compiled in (FRUSTUM) and the view has one,
 * other rays the volume's; either way the pieces meet one first_root (the compiler inlines
 * every call: two would double the shader). */
bool first_hit_entry(Ray ray, out float t_hit, out float f_entry, out float t_entry)
{
  float t0;
  float t1;
  f_entry = 1.0;
  t_entry = 0.0;
  if (!clip_to_volume(ray, t0, t1)) {
    return false;
  }
  t_entry = t0;
  int route = domain_route();
  int pieces = MAX_PIECES;
#if FRUSTUM
  bool view_ray = ray.depth_scale > 0.0 && surf.frustum_info.x > 0.5;
  FrustumPixel px;
  if (view_ray) {
    px = frustum_pixel(ray);
    pieces = frustum_slabs();
  }
#endif
  bool entered = false;
  float a = t0;
  for (int i = 0; i < pieces && a < t1; i++) {
    float b;
    REAL c[DEGREE + 1];
    float f_sign;
    bool searched;
#if FRUSTUM
    if (view_ray) {
      searched = frustum_piece(ray, px, i, t0, t1, a, b, c, f_sign);
      if (!(b > a)) {
        a = t0; /* a slab before the volume: the next starts at the entry again */
        continue;
      }
    }
    else
#endif
    {
      b = next_cut(ray, route, a, t1);
      searched = piece_coefficients(ray, route, a, b, c, f_sign);
    }
    if (!entered) {
      f_entry = f_sign;
      entered = true;
    }
    if (searched) {
      float s = float(first_root(c));
#if ISOLATE_FLOOR
      return s > 3.0e38; /* the bench's floor: the first piece that can vanish, its coefficients
                          * only (s is their sum there: false, but the compiler keeps them) */
#endif
      if (s >= 0.0) {
        t_hit = mix(a, b, s);
        return true;
      }
    }
    a = b;
  }
  return false;
}

bool first_hit(Ray ray, out float t_hit)
{
  float f_entry;
  float t_entry;
  return first_hit_entry(ray, t_hit, f_entry, t_entry);
}
