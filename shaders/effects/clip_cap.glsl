/* Effect `clip_cap`: where the volume boundary cuts the solid f < 0, the cut itself is drawn
 * (in cap_color), so the surface reads as a solid rather than an open shell. */

bool effect_clip_cap(float f_entry, float t_entry, Ray ray)
{
  return f_entry < 0.0 && t_entry > ray.t_near;
}
