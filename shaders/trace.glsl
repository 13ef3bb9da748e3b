/* Tracing a ray through the volume: the domain's pieces in order, blossom, first root. */

/* First root along the ray inside the volume; also reports f's sign where the ray enters. */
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
  float cuts[6];
  int count = domain_cuts(ray, t0, t1, cuts);
  for (int i = 0; i + 1 < count; i++) {
    float a = cuts[i];
    float b = cuts[i + 1];
    int block = locate_tetrahedron(ray.start + (0.5 * (a + b)) * ray.dir);
    /* Coefficients of one sign bound f away from zero on the whole tetrahedron: skip it. */
    if (b > a && surf.block_info[block].x > 0.5) {
      float c[DEGREE + 1];
      ray_coefficients(block, barycentric(block, ray.start + a * ray.dir),
                       barycentric(block, ray.start + b * ray.dir), c);
      if (i == 0) {
        f_entry = c[0];
      }
      float s = first_root(c);
      if (s >= 0.0) {
        t_hit = mix(a, b, s);
        return true;
      }
    }
    else if (i == 0 && b > a) {
      f_entry = surf.block_info[block].y;
    }
  }
  return false;
}

bool first_hit(Ray ray, out float t_hit)
{
  float f_entry;
  float t_entry;
  return first_hit_entry(ray, t_hit, f_entry, t_entry);
}
