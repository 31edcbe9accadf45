// Pseudo-topographic colour map (linear light), piecewise linear between stops in metres.
const int MAX_STOPS = 64;
uniform int u_cmapCount;
uniform float u_cmapHeight[MAX_STOPS];
uniform vec3 u_cmapColor[MAX_STOPS];

vec3 colormap(float hM) {
  if (hM <= u_cmapHeight[0]) return u_cmapColor[0];
  for (int i = 1; i < u_cmapCount; ++i) {
    if (hM <= u_cmapHeight[i]) {
      float f = (hM - u_cmapHeight[i - 1]) / max(u_cmapHeight[i] - u_cmapHeight[i - 1], 1e-6);
      return mix(u_cmapColor[i - 1], u_cmapColor[i], f);
    }
  }
  return u_cmapColor[u_cmapCount - 1];
}
