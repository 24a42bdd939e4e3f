#pragma once
// The one place GL is included. Mesa's libGL exports every core entry point, so prototypes
// suffice on Linux and no loader is needed.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
