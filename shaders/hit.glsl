/* What shading knows about a hit. Effects read it; they are assembled into shade_hit() by
 * the generator (addon/shadergen/effects.py), which includes only the selected ones. */

struct Hit {
  vec3 q;          /* hit point in q */
  vec3 world;      /* hit point in world space */
  vec3 normal;     /* unit world normal facing the viewer */
  vec3 to_eye;     /* unit world direction towards the eye */
  bool front;      /* the ray meets the side the gradient points away from (SURFER's front) */
  float grad_len;  /* |grad f| in q, relative to the coefficient scale */
  bool cap;        /* the hit is the cut of the volume boundary (clip_cap) */
};

Hit make_hit(vec3 q, vec3 grad_q, vec3 dir_q)
{
  mat3 world_from_q = mat3(surf.world_from_q);
  vec3 grad_world = transpose(inverse(world_from_q)) * grad_q;
  vec3 view_world = normalize(world_from_q * dir_q);
  Hit hit;
  hit.q = q;
  hit.world = (surf.world_from_q * vec4(q, 1.0)).xyz;
  hit.to_eye = -view_world;
  hit.front = dot(grad_world, view_world) < 0.0;
  float len = length(grad_world);
  /* A singular point has no normal: face the viewer instead of dividing by zero. */
  hit.normal = (len > 1e-30) ? grad_world / len : -view_world;
  if (dot(hit.normal, view_world) > 0.0) {
    hit.normal = -hit.normal;
  }
  hit.grad_len = length(grad_q);
  hit.cap = false;
  return hit;
}
