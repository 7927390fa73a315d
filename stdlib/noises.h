/* noises.h - the Advanced RenderMan name of Salt's noises.sl. */
#include "noises.sl"
