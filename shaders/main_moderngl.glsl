void main()
{
  vec4 color;
  float distance;
  float depth;
  if (!cast_pixel(v_clip, color, distance, depth)) {
    discard;
  }
  out_color = color;
  out_distance = distance;
  gl_FragDepth = depth;
}
