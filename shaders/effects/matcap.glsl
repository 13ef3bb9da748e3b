/* Effect `matcap`: Solid shading's MatCap. The image (bound as matcap_image) is looked up at
 * the view-space normal, uv = n.xy / 2 + 1/2, and multiplies the surface colour, as Blender's
 * Solid mode does. world_from_q q_from_view is the inverse view rotation. */

vec3 effect_matcap(Hit hit, vec3 base)
{
  mat3 world_from_view = mat3(surf.world_from_q) * mat3(surf.q_from_view);
  vec3 n = normalize(transpose(world_from_view) * hit.normal);
  return base * texture(matcap_image, 0.5 + 0.5 * n.xy).rgb;
}
