/* Effect `lighting`: solid shading by Blinn-Phong with a headlight and the view's key and fill
 * lights (a studio-like rig fixed to the camera). The key light is the one that casts shadows.
 * The scene's lights (effect `scene_lighting`) and a .jsurf file's (`surfer_lighting`) are
 * their own sources, compiled in only where the host gives such lights (effects.lit_by). */

vec2 effect_blinn_phong(vec3 n, vec3 to_eye, vec3 to_light, float intensity)
{
  float diffuse = max(dot(n, to_light), 0.0);
  vec3 halfway = normalize(to_light + to_eye);
  float specular = (diffuse > 0.0) ? pow(max(dot(n, halfway), 0.0), 40.0) : 0.0;
  return intensity * vec2(diffuse, specular);
}

vec3 effect_lighting(Hit hit, vec3 base)
{
  vec2 light = effect_blinn_phong(hit.normal, hit.to_eye, hit.to_eye, 0.45);
  light += KEY_VISIBILITY(hit) * effect_blinn_phong(hit.normal, hit.to_eye, surf.light_key.xyz, surf.light_key.w);
  light += effect_blinn_phong(hit.normal, hit.to_eye, surf.light_fill.xyz, surf.light_fill.w);
  return min(base * (0.2 + light.x) + 0.35 * vec3(light.y), vec3(1.0));
}
