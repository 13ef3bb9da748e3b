/* Two-sided Blinn-Phong: front/back colour by the side the ray meets (sign of the gradient
 * against the view, as SURFER does), a headlight and two lights fixed to the camera. */

vec3 blinn_phong(vec3 n, vec3 to_eye, vec3 to_light, float intensity)
{
  float diffuse = max(dot(n, to_light), 0.0);
  vec3 halfway = normalize(to_light + to_eye);
  float specular = (diffuse > 0.0) ? pow(max(dot(n, halfway), 0.0), 40.0) : 0.0;
  return intensity * vec3(diffuse, specular, 0.0);
}

vec4 shade(vec3 grad_world, vec3 view_world)
{
  float len = length(grad_world);
  bool front = dot(grad_world, view_world) < 0.0;
  /* A singular point has no normal: face the viewer instead of dividing by zero. */
  vec3 n = (len > 1e-30) ? grad_world / len : -view_world;
  if (dot(n, view_world) > 0.0) {
    n = -n;
  }
  vec4 base = front ? surf.front_color : surf.back_color;
  vec3 to_eye = -view_world;
  vec3 light = blinn_phong(n, to_eye, to_eye, 0.45);
  light += blinn_phong(n, to_eye, surf.light_key.xyz, surf.light_key.w);
  light += blinn_phong(n, to_eye, surf.light_fill.xyz, surf.light_fill.w);
  vec3 rgb = base.rgb * (0.2 + light.x) + 0.35 * vec3(light.y);
  return vec4(min(rgb, vec3(1.0)), base.a);
}
