/* One fragment: its ray's first hit (or the volume's cut, with clip_cap), depth and colour. */

/* World distance from the ray's start to the point at t; negative behind the start (an
 * orthographic near plane behind the view's origin). */
float signed_distance(Ray ray, float t)
{
  return t * length(mat3(surf.world_from_q) * ray.dir);
}

bool cast_surface(vec4 clip, out vec4 color, out float distance, out float frag_depth)
{
  Ray ray = fragment_ray(clip);
  vec4 layered;
  float t_front;
  if (CAST_LAYERS(ray, layered, t_front)) {
    vec3 front_q = ray.start + t_front * ray.dir;
    distance = signed_distance(ray, t_front);
    vec4 front_clip = surf.clip_from_q * vec4(front_q, 1.0);
    frag_depth = 0.5 * front_clip.z / front_clip.w + 0.5;
    color = layered;
    return true;
  }
  float t_hit;
  float f_entry;
  float t_entry;
  bool found = first_hit_entry(ray, t_hit, f_entry, t_entry);
  bool cap = CLIP_CAP(f_entry, t_entry, ray) && (!found || t_entry < t_hit);
  if (!found && !cap) {
    return false;
  }
  vec3 hit_q = ray.start + (cap ? t_entry : t_hit) * ray.dir;
  Hit hit = make_hit(hit_q, cap ? volume_normal(hit_q) : gradient_q(hit_q), ray.dir);
  hit.cap = cap;
  distance = signed_distance(ray, cap ? t_entry : t_hit);
  vec4 hit_clip = surf.clip_from_q * vec4(hit_q, 1.0);
  frag_depth = 0.5 * hit_clip.z / hit_clip.w + 0.5;
  color = shade_hit(hit);
  return true;
}
