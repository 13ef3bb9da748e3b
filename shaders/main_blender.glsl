/* Entry point inside Blender: interfaces are declared by GPUShaderCreateInfo. options.y
 * selects the output: 0 the shaded colour, 1 the ray distance (headless depth maps). */
void main()
{
  vec4 color;
  float distance;
  float depth;
  if (!cast_pixel(v_clip, color, distance, depth)) {
    discard;
  }
  frag_color = (surf.options.y > 0.5) ? vec4(distance, 0.0, 0.0, 1.0) : color;
  gl_FragDepth = depth;
}
