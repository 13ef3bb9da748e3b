/* Effect `surfer_lighting`: SURFER's lighting of a .jsurf file, its own lights and materials,
 * in place of the camera's rig; the file's lights cast no shadows. */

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
vec3 effect_surfer_lighting(Hit hit, vec3 base)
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
