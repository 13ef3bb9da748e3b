/* Effect `two_sided`: front and back colours by the side of the surface the ray meets. */

vec3 effect_two_sided(Hit hit)
{
  return hit.front ? surf.front_color.rgb : surf.back_color.rgb;
}
