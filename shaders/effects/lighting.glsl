/* Effect `lighting`. Solid shading: Blinn-Phong with a headlight and the view's key and fill
 * lights (a studio-like rig fixed to the camera). A .jsurf file's own lights and materials:
 * SURFER's lighting (scene_lights.z = 1, below). Material Preview / Rendered: the scene's
 * lights instead (scene_lights.x of them: sun, point, spot with colour times energy), Lambert
 * (albedo / pi times irradiance) plus a Blinn highlight, and the world colour as ambient.
 * The key light (the rig's, or the first scene light) is the one that casts shadows. */

vec2 effect_blinn_phong(vec3 n, vec3 to_eye, vec3 to_light, float intensity)
{
  float diffuse = max(dot(n, to_light), 0.0);
  vec3 halfway = normalize(to_light + to_eye);
  float specular = (diffuse > 0.0) ? pow(max(dot(n, halfway), 0.0), 40.0) : 0.0;
  return intensity * vec2(diffuse, specular);
}

vec3 scene_lighting(Hit hit, vec3 base)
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

vec3 srgb_encode(vec3 c)
{
  c = clamp(c, 0.0, 1.0);
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}

vec3 srgb_decode(vec3 c)
{
  c = clamp(c, 0.0, 1.0);
  return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(vec3(0.04045), c));
}

/* SURFER's lighting of a .jsurf file (jsurf's Shader): the material's colour times its ambient
 * intensity, and for each point light (colour times intensity) the diffuse term (colour times
 * light times diffuse intensity times n.l) and Blinn's specular term (light times specular
 * intensity times (n.h)^shininess), clamped at 1. jsurf computes in the colours of its picture
 * (display-referred sRGB), so the sum is taken there and converted back to linear. */
vec3 surfer_lighting(Hit hit, vec3 base)
{
  vec4 m = hit.front ? surf.surfer_front : surf.surfer_back;
  vec3 c = srgb_encode(base);
  vec3 rgb = c * m.x;
  for (int i = 0; i < MAX_SCENE_LIGHTS && i < int(surf.scene_lights.x); i++) {
    vec3 to_light = normalize(surf.light_position[i].xyz - hit.world);
    float lambert = dot(hit.normal, to_light);
    if (lambert > 0.0) {
      vec3 light = surf.light_color[i].rgb;
      vec3 halfway = normalize(to_light + hit.to_eye);
      rgb += lambert * m.y * c * light + pow(max(dot(hit.normal, halfway), 0.0), m.w) * m.z * light;
    }
  }
  return srgb_decode(min(rgb, vec3(1.0)));
}

vec3 effect_lighting(Hit hit, vec3 base)
{
  if (surf.scene_lights.z > 0.5) {
    return surfer_lighting(hit, base);
  }
  if (surf.scene_lights.x > 0.5) {
    return scene_lighting(hit, base);
  }
  vec2 light = effect_blinn_phong(hit.normal, hit.to_eye, hit.to_eye, 0.45);
  light += KEY_VISIBILITY(hit) * effect_blinn_phong(hit.normal, hit.to_eye, surf.light_key.xyz, surf.light_key.w);
  light += effect_blinn_phong(hit.normal, hit.to_eye, surf.light_fill.xyz, surf.light_fill.w);
  return min(base * (0.2 + light.x) + 0.35 * vec3(light.y), vec3(1.0));
}
