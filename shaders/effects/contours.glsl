/* Effect `contours`: dark iso-lines every effect_params.x units of a chosen quantity, about a
 * tenth of a band wide: the world coordinate along contour_axis.xyz, or (contour_axis.w = 1)
 * the distance from the object's origin. */

vec3 effect_contours(Hit hit, vec3 color)
{
  float spacing = surf.effect_params.x;
  vec3 origin = surf.world_from_q[3].xyz;
  float value = (surf.contour_axis.w > 0.5) ? length(hit.world - origin) : dot(hit.world, surf.contour_axis.xyz);
  float phase = abs(fract(value / spacing + 0.5) - 0.5);
  return (phase < 0.05) ? color * 0.35 : color;
}
