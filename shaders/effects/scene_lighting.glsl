/* Effect `scene_lighting` (Material Preview, Rendered): the scene's lights instead of the
 * camera's rig (scene_lights.x of them: sun, point, spot with colour times energy), Lambert
 * (albedo / pi times irradiance) plus a Blinn highlight, and the world colour as ambient. The
 * first scene light is the key light, the one that casts shadows. */

vec3 effect_scene_lighting(Hit hit, vec3 base)
{
  vec3 rgb = base * surf.ambient.rgb;
  for (int i = 0; i < MAX_SCENE_LIGHTS && i < int(surf.scene_lights.x); i++) {
    vec4 where = surf.light_position[i];
    vec3 to_light = normalize(where.xyz);
    float irradiance = 1.0;
    if (where.w > 0.5) { /* point or spot: inverse square */
      vec3 offset = where.xyz - hit.world;
      to_light = normalize(offset);
      irradiance = 1.0 / (4.0 * 3.14159265 * dot(offset, offset));
      if (where.w > 1.5 && dot(-to_light, surf.light_direction[i].xyz) < surf.light_color[i].w) {
        irradiance = 0.0;
      }
    }
    float visibility = (i == 0) ? KEY_VISIBILITY(hit) : 1.0;
    vec2 lit = effect_blinn_phong(hit.normal, hit.to_eye, to_light, irradiance * visibility);
    rgb += surf.light_color[i].rgb * (base * lit.x / 3.14159265 + 0.05 * vec3(lit.y));
  }
  return min(rgb, vec3(1.0));
}
