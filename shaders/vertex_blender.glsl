/* A screen-aligned rectangle over the view volume's bounding cube (max|q_i| <= 1), at a depth
 * inside the clip range: every pixel whose ray may meet the volume is cast, whatever clip
 * planes cut the cube (drawing the cube's faces lost the pixels where the near or far plane
 * cut them away). position.xy in [0, 1] picks the rectangle's corner. The fragment shader
 * writes the surface's own depth. */
void main()
{
  vec2 lo = vec2(1.0);
  vec2 hi = vec2(-1.0);
  bool behind = false;
  for (int i = 0; i < 8; i++) {
    vec3 corner = vec3((i & 1) != 0 ? 1.0 : -1.0, (i & 2) != 0 ? 1.0 : -1.0, (i & 4) != 0 ? 1.0 : -1.0);
    vec4 c = surf.clip_from_q * vec4(corner, 1.0);
    if (c.w <= 0.0) {
      behind = true; /* a corner behind the eye: the cube may cover the whole screen */
    }
    else {
      lo = min(lo, c.xy / c.w);
      hi = max(hi, c.xy / c.w);
    }
  }
  if (behind) {
    lo = vec2(-1.0);
    hi = vec2(1.0);
  }
  lo = clamp(lo, -1.0, 1.0);
  hi = clamp(hi, -1.0, 1.0);
  v_clip = vec4(mix(lo, hi, position.xy), 0.0, 1.0);
  gl_Position = v_clip;
}
