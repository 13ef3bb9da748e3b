/* Effect `singular_glow`: where |grad f| is small relative to the coefficients (the nodes of
 * record surfaces) the colour turns to a glow, fully at |grad f| = 0. */

vec3 effect_singular_glow(Hit hit, vec3 color)
{
  float glow = exp(-hit.grad_len / surf.effect_params.y);
  return mix(color, vec3(1.0, 0.95, 0.3), glow);
}
