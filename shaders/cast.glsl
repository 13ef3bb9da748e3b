/* One ray: volume clip, blossom (ray_coefficients), first root, depth and colour. */

bool cast_surface(vec4 clip, out vec4 color, out float distance, out float frag_depth)
{
  Ray ray = fragment_ray(clip);
  float t0;
  float t1;
  if (!clip_to_volume(ray, t0, t1)) {
    return false;
  }
  float c[DEGREE + 1];
  ray_coefficients(barycentric(ray.start + t0 * ray.dir), barycentric(ray.start + t1 * ray.dir), c);
  float s = first_root(c);
  if (s < 0.0) {
    return false;
  }
  vec3 hit = ray.start + mix(t0, t1, s) * ray.dir;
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
