/* One pixel: its ray, then the silhouette pass of `aa` where that effect is compiled in. */

bool cast_pixel(vec4 clip, out vec4 color, out float distance, out float depth)
{
  bool hit = cast_surface(clip, color, distance, depth);
  return ANTIALIAS(clip, hit, color, distance, depth);
}
