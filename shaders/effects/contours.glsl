/* Effect `contours`: dark iso-lines of world height z every effect_params.x units, about a
 * tenth of a band wide. */

vec3 effect_contours(Hit hit, vec3 color)
{
  float spacing = surf.effect_params.x;
  float phase = abs(fract(hit.world.z / spacing + 0.5) - 0.5);
  return (phase < 0.05) ? color * 0.35 : color;
}
