#version 330 core
/* Full-screen quad: every pixel's ray is cast; v_clip carries clip coordinates. */
in vec2 position;
out vec4 v_clip;

void main()
{
  v_clip = vec4(position, 0.0, 1.0);
  gl_Position = v_clip;
}
