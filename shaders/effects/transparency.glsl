/* Effect `transparency`: every root along the ray, up to TRANSPARENCY_LAYERS, each shaded and
 * blended back to front with opacity effect_params.w (in X-ray, scene_lights.y = 1, averaged
 * instead). After a root at s the search goes on
 * in the part of the segment past s + TRANSPARENCY_GAP (de Casteljau split there). */

bool effect_transparency(Ray ray, out vec4 color, out float t_front)
{
  color = vec4(0.0);
  t_front = 0.0;
  float t0;
  float t1;
  if (!clip_to_volume(ray, t0, t1)) {
    return false;
  }
  float layers[TRANSPARENCY_LAYERS];
  int n = 0;
  int route = domain_route();
  float a = t0;
  for (int i = 0; i < MAX_PIECES && a < t1 && n < TRANSPARENCY_LAYERS; i++) {
    float b = next_cut(ray, route, a, t1);
    int block = piece_block(ray, route, a, b);
    if (piece_can_vanish(block, a, b)) {
      REAL c[DEGREE + 1];
      piece_coefficients(ray, block, a, b, c);
      float lo = 0.0; /* c covers [lo, 1] of this segment */
      for (int k = 0; k < TRANSPARENCY_LAYERS && n < TRANSPARENCY_LAYERS; k++) {
        float s = float(first_root(c));
        if (s < 0.0) {
          break;
        }
        layers[n] = mix(a, b, lo + (1.0 - lo) * s);
        n++;
        float next = s + TRANSPARENCY_GAP / (1.0 - lo);
        if (next >= 1.0) {
          break;
        }
        REAL left[DEGREE + 1];
        REAL right[DEGREE + 1];
        split_bernstein(c, next, left, right);
        c = right;
        lo = lo + (1.0 - lo) * next;
      }
    }
    a = b;
  }
  if (n == 0) {
    return false;
  }
  float alpha = surf.effect_params.w;
  vec3 premultiplied = vec3(0.0);
  vec3 total = vec3(0.0);
  float coverage = 0.0;
  for (int i = n - 1; i >= 0; i--) {
    vec3 q = ray.start + layers[i] * ray.dir;
    vec3 rgb = shade_hit(make_hit(q, gradient_q(q), ray.dir)).rgb;
    premultiplied = rgb * alpha + premultiplied * (1.0 - alpha);
    coverage = alpha + coverage * (1.0 - alpha);
    total += rgb;
  }
  color = vec4(premultiplied / coverage, coverage);
  if (surf.scene_lights.y > 0.5) {
    /* X-ray, as Blender composites its own objects there (weighted blended, order
     * independent): the layers' colours averaged, and the surface covers like a closed mesh,
     * two layers' worth, so that a mesh in front of or behind it keeps its share. */
    float two = alpha + alpha * (1.0 - alpha);
    color = vec4(total / float(n), n > 1 ? two : alpha);
  }
  t_front = layers[0];
  return true;
}
