/* Ray set-up shared by every host: unproject the fragment, clip to the view volume. */

struct Ray {
  vec3 start;   /* contract ray start (eye, or eye plane when orthographic), in q */
  vec3 dir;     /* unit direction in q */
  float t_near; /* where the search may begin (near plane or 0) */
};

Ray fragment_ray(vec4 clip)
{
  vec2 ndc = clip.xy / clip.w;
  vec4 near_h = surf.q_from_clip * vec4(ndc, -1.0, 1.0);
  vec4 far_h = surf.q_from_clip * vec4(ndc, 1.0, 1.0);
  vec3 near_q = near_h.xyz / near_h.w;
  vec3 far_q = far_h.xyz / far_h.w;
  Ray ray;
  ray.dir = normalize(far_q - near_q);
  ray.start = near_q - ray.dir * dot(near_q - surf.eye_q.xyz, ray.dir);
  ray.t_near = max(dot(near_q - ray.start, ray.dir), 0.0);
  return ray;
}

/* Entry and exit distances of the ray in the view volume; false when it misses. */
bool clip_to_volume(Ray ray, out float t0, out float t1)
{
  if (surf.options.x > 0.5) {
    vec3 inv = 1.0 / ray.dir;
    vec3 lo = (-1.0 - ray.start) * inv;
    vec3 hi = (1.0 - ray.start) * inv;
    vec3 tmin = min(lo, hi);
    vec3 tmax = max(lo, hi);
    t0 = max(max(tmin.x, tmin.y), tmin.z);
    t1 = min(min(tmax.x, tmax.y), tmax.z);
  }
  else {
    float b = dot(ray.start, ray.dir);
    float c = dot(ray.start, ray.start) - 1.0;
    float disc = b * b - c;
    if (disc <= 0.0) {
      return false;
    }
    float root = sqrt(disc);
    /* Stable form of the two roots of t^2 + 2bt + c (no cancellation when b*b >> c). */
    if (b == 0.0) {
      t0 = -root;
      t1 = root;
    }
    else {
      float q = -(b + sign(b) * root);
      t0 = (b > 0.0) ? q : c / q;
      t1 = (b > 0.0) ? c / q : q;
    }
  }
  t0 = max(t0, ray.t_near);
  return t1 > t0;
}

vec4 barycentric(vec3 q)
{
  return surf.bary_from_q * vec4(q, 1.0);
}
