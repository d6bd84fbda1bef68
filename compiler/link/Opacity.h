// Whether a shader leaves the opacity of a surface equal to Os: the frame loop may then treat
// an opaque primitive (Os = 1) as opaque before shading it, and skip the parts of a closed
// surface that its front hides (runtime/geom/Split.cpp).
#pragma once

#include "compiler/frontend/Ast.h"

namespace tessera::sl {

// True when no function of the module can change the global Oi to anything but Os: every
// assignment to Oi is `Oi = Os`, and Oi is never an argument of a user function (an output
// formal could write it) nor of a built-in that writes its argument (setcomp & co.).
// Conservative: false whenever in doubt.
bool opacityIsOs(const Module& module);

}  // namespace tessera::sl
