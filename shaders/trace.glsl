/* Tracing a ray through the volume: the domain's pieces in order, blossom, first root. */

/* The block (tetrahedron or inner ball) holding the piece [a, b] of a ray's segment. */
int piece_block(Ray ray, int route, float a, float b)
{
  return route_block(route, ray.start + (0.5 * (a + b)) * ray.dir);
}

/* The univariate Bernstein coefficients c of f along the piece [a, b] in its block. */
void piece_coefficients(Ray ray, int block, float a, float b, out REAL c[DEGREE + 1])
{
  ray_coefficients(block, barycentric(block, ray.start + a * ray.dir), barycentric(block, ray.start + b * ray.dir),
                   c);
}

/* False when the piece is empty or its block's coefficients have one sign (f cannot vanish
 * there: skipped unread). */
bool piece_can_vanish(int block, float a, float b)
{
  return b > a && surf.block_info[block].x > 0.5;
}

/* Each loop below scans cheaply for the next piece that can vanish, then computes its
 * coefficients and searches it. A CPU rasterizer (llvmpipe) runs both sides of every branch
 * under a lane mask: with the scan inside the costly body, every piece — every empty slab of
 * the frustum form, and the other domain's code with it — paid for a whole search
 * (bench/performance.md). */

/* The first root along a view ray from the frustum form's strips, slab by slab; f_entry: f's
 * sign where the ray enters. */
#if FRUSTUM
bool frustum_first_hit(Ray ray, FrustumPixel px, float t0, float t1, out float t_hit, out float f_entry)
{
  int slabs = frustum_slabs();
  int entry_slab = -1;
  f_entry = 1.0;
  int s = 0;
  for (int visit = 0; visit < FRUSTUM_SLABS && s < slabs; visit++) {
    float a;
    float b;
    float lo;
    float hi;
    int strip = -1;
    for (; s < slabs; s++) {
      if (frustum_depth(s) * ray.depth_scale >= t1) {
        s = slabs; /* past the segment */
        break;
      }
      if (frustum_span(ray, s, t0, t1, a, b, lo, hi)) {
        strip = frustum_strip(px, s);
        if (entry_slab < 0) {
          entry_slab = s;
          f_entry = strip == EMPTY_NEGATIVE ? -1.0 : 1.0;
        }
        if (strip >= 0) {
          break;
        }
      }
    }
    if (strip < 0) {
      return false;
    }
    float c[DEGREE + 1];
    frustum_strip_coefficients(px, strip, lo, hi, c);
    if (s == entry_slab) {
      f_entry = c[0];
    }
    float root = float(first_root(c));
#if ISOLATE_FLOOR
    return root > 3.0e38; /* the bench's floor: the first piece that can vanish, its coefficients
                           * only (root is their sum there: false, but the compiler keeps them) */
#endif
    if (root >= 0.0) {
      t_hit = mix(a, b, root);
      return true;
    }
    s++;
  }
  return false;
}
#endif

/* The first root along a ray from the volume's form, piece by piece (one per tetrahedron or
 * the inner ball crossed). */
bool volume_first_hit(Ray ray, float t0, float t1, out float t_hit, out float f_entry)
{
  int route = domain_route();
  f_entry = 1.0;
  bool entered = false;
  float a = t0;
  for (int visit = 0; visit < MAX_PIECES && a < t1; visit++) {
    float b = t1;
    int block = -1;
    for (int i = 0; i < MAX_PIECES && a < t1; i++) {
      b = next_cut(ray, route, a, t1);
      block = piece_block(ray, route, a, b);
      if (!entered) {
        f_entry = surf.block_info[block].y;
        entered = true;
      }
      if (piece_can_vanish(block, a, b)) {
        break;
      }
      block = -1;
      a = b;
    }
    if (block < 0) {
      return false;
    }
    REAL c[DEGREE + 1];
    piece_coefficients(ray, block, a, b, c);
    if (a == t0) {
      f_entry = float(c[0]);
    }
    float root = float(first_root(c));
#if ISOLATE_FLOOR
    return root > 3.0e38;
#endif
    if (root >= 0.0) {
      t_hit = mix(a, b, root);
      return true;
    }
    a = b;
  }
  return false;
}

/* First root along the ray inside the volume; also reports f's sign where the ray enters and
 * where it enters (t_entry). View rays read the frustum form where it is compiled in (FRUSTUM)
 * and the view has one, other rays the volume's where it is (VOLUME_RAYS). */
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
#if ISOLATE_NO_SEARCH
  /* The bench's shared part (bench/performance.py): every ray that meets the volume is shaded
   * where it enters, no root searched: the ray set-up, the gradient and the shading that the
   * seed and the default both pay. */
  t_hit = t0;
  return true;
#else
#if FRUSTUM
  if (ray.depth_scale > 0.0 && surf.frustum_info.x > 0.5) {
    FrustumPixel px = frustum_pixel(ray);
    if (px.centred) {
      return frustum_first_hit(ray, px, t0, t1, t_hit, f_entry);
    }
  }
#endif
#if VOLUME_RAYS
  return volume_first_hit(ray, t0, t1, t_hit, f_entry);
#else
  /* Every ray this program casts is a view ray through a pixel centre, and every view that
   * shows the volume has a form (generator.volume_rays): the volume's path is not compiled in.
   * A CPU rasterizer runs all of a shader's code on every pixel, branches taken or not
   * (bench/branches.md), so a path no ray takes is not free there. */
  return false;
#endif
#endif
}

bool first_hit(Ray ray, out float t_hit)
{
  float f_entry;
  float t_entry;
  return first_hit_entry(ray, t_hit, f_entry, t_entry);
}
