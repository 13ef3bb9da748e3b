/* One ray: volume clip, the domain's pieces in order (blossom, first root), then depth and
 * colour at the first hit. */

bool cast_surface(vec4 clip, out vec4 color, out float distance, out float frag_depth)
{
  Ray ray = fragment_ray(clip);
  float t0;
  float t1;
  if (!clip_to_volume(ray, t0, t1)) {
    return false;
  }
  float cuts[6];
  int count = domain_cuts(ray, t0, t1, cuts);
  bool found = false;
  float t_hit = 0.0;
  for (int i = 0; i + 1 < count && !found; i++) {
    float a = cuts[i];
    float b = cuts[i + 1];
    int block = locate_tetrahedron(ray.start + (0.5 * (a + b)) * ray.dir);
    /* Coefficients of one sign bound f away from zero on the whole tetrahedron: skip it. */
    if (b > a && surf.block_info[block].x > 0.5) {
      float c[DEGREE + 1];
      ray_coefficients(block, barycentric(block, ray.start + a * ray.dir),
                       barycentric(block, ray.start + b * ray.dir), c);
      float s = first_root(c);
      if (s >= 0.0) {
        found = true;
        t_hit = mix(a, b, s);
      }
    }
  }
  if (!found) {
    return false;
  }
  vec3 hit = ray.start + t_hit * ray.dir;
  vec3 grad_q = gradient_q(hit);
  mat3 world_from_q = mat3(surf.world_from_q);
  vec3 grad_world = transpose(inverse(world_from_q)) * grad_q;
  vec3 view_world = normalize(world_from_q * ray.dir);
  distance = length(world_from_q * (hit - ray.start));
  vec4 hit_clip = surf.clip_from_q * vec4(hit, 1.0);
  frag_depth = 0.5 * hit_clip.z / hit_clip.w + 0.5;
  color = shade(grad_world, view_world);
  return true;
}
