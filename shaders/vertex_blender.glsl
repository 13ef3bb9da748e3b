/* The view volume's bounding cube in q, drawn back faces only, so the rays of every pixel it
 * covers are cast whether the camera is outside or inside it. */
void main()
{
  v_clip = surf.clip_from_q * vec4(position, 1.0);
  gl_Position = v_clip;
}
