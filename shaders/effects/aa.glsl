/* Effect `aa`: supersampling along silhouettes only. Where the 2x2 pixel quad disagrees on
 * hit or miss (fwidth of the hit flag), the pixel casts four more rays on a rotated grid and
 * averages them; coverage goes to alpha. Elsewhere nothing more is done. */

const vec2 AA_OFFSETS[4] = vec2[4](vec2(0.125, 0.375), vec2(-0.375, 0.125), vec2(-0.125, -0.375),
                                   vec2(0.375, -0.125));

bool effect_aa(vec4 clip, bool hit, inout vec4 color, inout float distance, inout float depth)
{
  vec2 ndc = clip.xy / clip.w;
  vec2 step_x = dFdx(ndc);
  vec2 step_y = dFdy(ndc);
  if (fwidth(hit ? 1.0 : 0.0) == 0.0) {
    return hit;
  }
  vec3 sum = vec3(0.0);
  int hits = 0;
  float nearest = 1e30;
  for (int i = 0; i < 4; i++) {
    vec2 sub = ndc + AA_OFFSETS[i].x * step_x + AA_OFFSETS[i].y * step_y;
    vec4 c;
    float d;
    float z;
    if (cast_surface(vec4(sub, 0.0, 1.0), c, d, z)) {
      sum += c.rgb;
      hits++;
      if (d < nearest) {
        nearest = d;
        distance = d;
        depth = z;
      }
    }
  }
  if (hits == 0) {
    return false;
  }
  color = vec4(sum / float(hits), float(hits) / 4.0);
  return true;
}
