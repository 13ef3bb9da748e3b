/* How a selected object looks: the Blender host sets surf.selection for selected objects (the
 * theme's colour of a selected or the active object) and shade_hit() ends here. Silhouettes and
 * the cut by the volume's boundary are drawn in that colour, as Blender outlines a selected
 * mesh; w = 0 (not selected, every other host) leaves the colour as it is.
 *
 * A silhouette is where the normal turns across the view, n.v = 0 (q's n and v). Near it n.v
 * goes as sqrt(2 delta / r) (delta pixels from the silhouette, r the curvature radius in pixels),
 * so delta = (n.v) / (2 |d(n.v)/d pixel|); the rate comes from the normal one pixel further
 * towards the silhouette (the screen direction of n's part across the view), lifted onto the
 * tangent plane. The cut is where b = 1 - |q| (box: 1 - max|q_i|) is small against its rate of
 * change per pixel. A pixel's footprint in q is clip w * (NDC pixel) / P[0][0] in view units; a
 * step s across the screen moves the hit along the surface by s - v (s.n) / (v.n) (staying on
 * the tangent plane), so b changes at most by |P_v (g - n (g.v) / (n.v))| per unit of s,
 * g = grad b, P_v projecting out the view direction. Both marks are SELECTION_RIM_PIXELS wide.
 * Where the shaded colour is close to the theme's (an orange surface, Blender's orange theme),
 * the rim takes a darker shade of it, so that it still shows. */

#define SELECTION_RIM_PIXELS 2.0
#define SELECTION_CONTRAST 0.3

vec3 selection_rim(Hit hit, vec3 color)
{
  if (surf.selection.w <= 0.0) {
    return color;
  }
  mat3 world_from_q = mat3(surf.world_from_q);
  vec3 n = normalize(transpose(world_from_q) * hit.normal);
  vec3 v = normalize(inverse(world_from_q) * hit.to_eye);
  float nv = dot(n, v);
  float nv_safe = sign(nv) * max(abs(nv), 1e-3);
  float w = (surf.clip_from_q * vec4(hit.q, 1.0)).w;
  float footprint = abs(w) * surf.selection.w / surf.projection[0][0] * length(surf.q_from_view[0].xyz);
  float rim = 0.0;
  vec3 towards = n - nv * v;
  if (length(towards) > 1e-6) {
    vec3 s = footprint * normalize(towards);
    vec3 tau = s - v * (dot(s, n) / nv_safe);
    float shrink = min(1.0, 8.0 * footprint / length(tau)); /* a grazing view: a shorter step */
    vec3 further = gradient_q(hit.q + shrink * tau);
    float rate = abs(abs(dot(normalize(further), v)) - abs(nv)) / shrink;
    float delta = abs(nv) / max(2.0 * rate, 1e-30);
    rim = 1.0 - smoothstep(SELECTION_RIM_PIXELS - 0.5, SELECTION_RIM_PIXELS + 0.5, delta);
  }
  vec3 a = abs(hit.q);
  bool box = surf.options.x > 0.5;
  float inside = 1.0 - (box ? max(a.x, max(a.y, a.z)) : length(hit.q));
  vec3 g = box ? ((a.x >= max(a.y, a.z)) ? vec3(sign(hit.q.x), 0.0, 0.0)
                                         : (a.y >= a.z) ? vec3(0.0, sign(hit.q.y), 0.0) : vec3(0.0, 0.0, sign(hit.q.z)))
               : normalize(hit.q);
  vec3 across = g - n * (dot(g, v) / nv_safe);
  float cut_rate = length(across - dot(across, v) * v);
  float pixels = inside / max(footprint * cut_rate, 1e-30);
  rim = max(rim, 1.0 - smoothstep(SELECTION_RIM_PIXELS - 0.5, SELECTION_RIM_PIXELS + 0.5, pixels));
  vec3 mark = surf.selection.rgb;
  mark *= (distance(color, mark) < SELECTION_CONTRAST) ? 0.5 : 1.0;
  return mix(color, mark, rim);
}
