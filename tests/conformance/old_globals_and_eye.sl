// `Ps` in a surface is P; "eye" is "camera" space (both warned).
// warning: 5:26: `Ps` is not a global of surface shaders
// warning: 5:31: "eye" is RenderMan's old name
// expect: Ci = 0 0 0
surface t() { Ci = color(Ps - transform("eye", "current", P)); }
